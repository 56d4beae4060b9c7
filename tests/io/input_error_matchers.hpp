#pragma once
// Test helper: run a reader and check that it throws InputError at the
// expected line with a message containing the expected words.

#include <gtest/gtest.h>

#include <string>

#include "cellstress/io/input_error.hpp"

template <class Read>
void expect_input_error(Read read, const std::string& file, long line, const std::string& words) {
  try {
    read();
    ADD_FAILURE() << "no InputError; expected line " << line << ": " << words;
  } catch (const cellstress::io::InputError& error) {
    EXPECT_EQ(error.file(), file) << error.what();
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_NE(error.message().find(words), std::string::npos) << error.what();
    const std::string prefix = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
    EXPECT_EQ(std::string(error.what()).rfind(prefix, 0), 0u) << error.what();
  }
}
