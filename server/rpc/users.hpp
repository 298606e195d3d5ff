#pragma once
/// Who may call rhizod: the users of a token file (`--token-file`). The file holds either one
/// bare token (today's shared secret: every caller is the user "default", an admin) or one user
/// per line, `name token` or `name token admin`; blank lines and lines starting with '#' are
/// skipped. Names are [A-Za-z0-9._-]+ and unique, tokens are unique and hold no spaces. An
/// admin may cancel any job, any other user only their own. Without a token file there is no
/// authentication: every caller is anonymous (owner "") and may cancel anything.
/// Thread-safety: immutable after `load`.

#include <string>
#include <vector>

#include "core/base/status.hpp"

namespace rhizo::server {

struct User {
    std::string name;  ///< recorded as the owner of the jobs it submits; "" = anonymous
    std::string token;
    bool admin = false;
};

class Users {
  public:
    /// No authentication: `find` accepts any call as the anonymous admin.
    Users() = default;
    /// Reads a token file; errors name the file and the line.
    static Result<Users> load(const std::string& path);
    /// Parses the text of a token file (`path` only for messages).
    static Result<Users> parse(const std::string& text, const std::string& path);
    bool required() const noexcept { return !users_.empty(); }
    /// The user whose token the `authorization` value "Bearer <token>" carries, compared in time
    /// independent of where (and with which user) it differs; nullptr when none.
    const User* find(const std::string& authorization) const;
    const std::vector<User>& all() const noexcept { return users_; }

  private:
    std::vector<User> users_;
};

}  // namespace rhizo::server
