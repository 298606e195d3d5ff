// The stored form of a spec alone: protobuf JSON with proto field names and every field
// printed (so equal specs store equal text), strict reading, and the spec hash over the model
// version, the kind, the spec and the inputs' hashes.
#include "server/convert/spec_json.hpp"

#include <gtest/gtest.h>

namespace rhizo::server {
namespace {

TEST(SpecJson, EqualSpecsPrintTheSameTextWithProtoNamesAndEveryField) {
    v1::JobSpec a, b;
    a.mutable_specimen()->set_porosity(0.25);
    a.mutable_specimen()->add_box_m(0.02);
    b.mutable_specimen()->add_box_m(0.02);
    b.mutable_specimen()->set_porosity(0.25);  // set in another order
    EXPECT_EQ(toJson(a), toJson(b));
    const std::string text = toJson(a);
    EXPECT_NE(text.find("\"box_m\""), std::string::npos) << text;      // proto field names
    EXPECT_NE(text.find("\"dimension\""), std::string::npos) << text;  // unset: printed too
    v1::JobSpec back;
    ASSERT_TRUE(fromJson(text, back, "stored spec").isOk());
    EXPECT_EQ(back.specimen().porosity(), 0.25);
    EXPECT_EQ(toJson(back), text);
}

TEST(SpecJson, ReadingIsStrictAndNamesWhatWasRead) {
    v1::JobSpec spec;
    const Status unknown = fromJson(R"({"specimen": {"porosityy": 0.2}})", spec, "stored spec");
    EXPECT_EQ(unknown.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(unknown.message().rfind("stored spec: ", 0), 0u) << unknown.message();
    EXPECT_NE(unknown.message().find("porosityy"), std::string::npos) << unknown.message();
    EXPECT_EQ(fromJson("{not json", spec, "sweep.axes").message().rfind("sweep.axes: ", 0), 0u);
}

TEST(SpecJson, TheHashCoversModelVersionKindSpecAndInputs) {
    const std::string json = R"({"specimen":{}})";
    const std::string h = specHash("rhizo-1", 1, json, {"a", "b"});
    EXPECT_EQ(h.size(), 16u);  // 64 bits in hex
    EXPECT_EQ(h.find_first_not_of("0123456789abcdef"), std::string::npos) << h;
    EXPECT_EQ(specHash("rhizo-1", 1, json, {"a", "b"}), h);  // a pure function
    EXPECT_NE(specHash("rhizo-2", 1, json, {"a", "b"}), h);
    EXPECT_NE(specHash("rhizo-1", 2, json, {"a", "b"}), h);
    EXPECT_NE(specHash("rhizo-1", 1, R"({"growth":{}})", {"a", "b"}), h);
    EXPECT_NE(specHash("rhizo-1", 1, json, {"a"}), h);
    EXPECT_NE(specHash("rhizo-1", 1, json, {"a", "c"}), h);
    // Fields are separated: moving text from one field to the next changes the hash.
    EXPECT_NE(specHash("rhizo-1", 1, json, {"ab"}), specHash("rhizo-1", 1, json, {"a", "b"}));
}

}  // namespace
}  // namespace rhizo::server
