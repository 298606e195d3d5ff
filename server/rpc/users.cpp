#include "server/rpc/users.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

namespace rhizo::server {

namespace {

/// Compares in time independent of where the strings differ.
bool sameSecret(const std::string& a, const std::string& b) {
    unsigned char diff = a.size() == b.size() ? 0 : 1;
    for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
        diff |= static_cast<unsigned char>(a[k] ^ b[k]);
    }
    return diff == 0;
}

bool validName(const std::string& name) {
    return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    });
}

std::vector<std::string> words(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

Status badLine(const std::string& path, int line, const std::string& why) {
    return invalidArgument("token file " + path + ":" + std::to_string(line) + ": " + why);
}

}  // namespace

Result<Users> Users::load(const std::string& path) {
    std::ifstream in(path);
    if (!in) return Status(StatusCode::kNotFound, "cannot read token file " + path);
    std::stringstream text;
    text << in.rdbuf();
    return parse(text.str(), path);
}

Result<Users> Users::parse(const std::string& text, const std::string& path) {
    std::vector<std::vector<std::string>> lines;
    std::vector<int> numbers;
    std::istringstream in(text);
    int number = 0;
    for (std::string line; std::getline(in, line);) {
        ++number;
        auto w = words(line);
        if (w.empty() || w[0][0] == '#') continue;
        lines.push_back(std::move(w));
        numbers.push_back(number);
    }
    if (lines.empty()) return invalidArgument("token file " + path + " is empty");
    Users users;
    if (lines.size() == 1 && lines[0].size() == 1) {  // one bare token, as before owners
        users.users_.push_back({"default", lines[0][0], true});
        return users;
    }
    std::set<std::string> names, tokens;
    for (std::size_t k = 0; k < lines.size(); ++k) {
        const auto& w = lines[k];
        const int at = numbers[k];
        if (w.size() < 2 || w.size() > 3 || (w.size() == 3 && w[2] != "admin")) {
            return badLine(path, at, "expected 'name token' or 'name token admin'");
        }
        if (!validName(w[0])) return badLine(path, at, "name '" + w[0] + "': use [A-Za-z0-9._-]");
        if (!names.insert(w[0]).second) return badLine(path, at, "user '" + w[0] + "' again");
        if (!tokens.insert(w[1]).second) {
            return badLine(path, at, "the token of '" + w[0] + "' is another user's too");
        }
        users.users_.push_back({w[0], w[1], w.size() == 3});
    }
    return users;
}

const User* Users::find(const std::string& authorization) const {
    const User* found = nullptr;
    for (const User& u : users_) {  // every token compared: no early exit
        if (sameSecret(authorization, "Bearer " + u.token)) found = &u;
    }
    return found;
}

}  // namespace rhizo::server
