#pragma once
/// A spec's JSON "commented by field name": re-printed two spaces a level (arrays of numbers on
/// one line), every leaf followed by a `//` line comment taken from the server's field table
/// (ResolveSpecResponse.request_fields, matched by path): the range the server checks it
/// against (with its unit), else its unit, and an enum's values. The spec reader
/// (spec_file.hpp) skips `//` comments, so the text stays valid input as printed.
/// Thread-safety: pure functions.

#include <google/protobuf/repeated_ptr_field.h>

#include <string>

#include "rhizo/v1/service.pb.h"

namespace rhizo::cli {

/// `json` (a JobSpec's JSON) with a comment after each field the table describes.
std::string commentedSpec(const std::string& json,
                          const google::protobuf::RepeatedPtrField<v1::SpecField>& fields);

/// The comment of one field (without "//"): "(0, 1)", "[m]", "one of A|B"; "" when the table
/// says nothing of it.
std::string fieldComment(const v1::SpecField& field);

/// An enum field's values as one word: "A|B|C" ("" for a field that is no enum).
std::string choicesText(const v1::SpecField& field);

}  // namespace rhizo::cli
