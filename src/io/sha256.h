#pragma once
// SHA-256 (FIPS 180-4), for naming the input a generated file came from.
#include <string>

namespace heavekit::io {
std::string sha256_hex(const std::string& bytes);
}
