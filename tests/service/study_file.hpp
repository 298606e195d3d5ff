#pragma once
// A spec file of tests/studies/ (RHIZO_STUDIES, set by tests/service/CMakeLists.txt) read through
// the service's JSON reader, as `rhizo submit` reads it.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "rhizo/v1/jobs.pb.h"
#include "server/convert/spec_json.hpp"

namespace rhizo::server::testing {

/// tests/studies/<folder>/<name> as a job spec; a file that does not parse fails the test.
inline v1::JobSpec loadStudy(const std::string& folder, const std::string& name) {
    const std::string path = std::string(RHIZO_STUDIES) + "/" + folder + "/" + name;
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    v1::JobSpec spec;
    const Status s = fromJson(text.str(), spec, path);
    EXPECT_TRUE(s.isOk()) << s.toString();
    return spec;
}

}  // namespace rhizo::server::testing
