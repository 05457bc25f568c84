#pragma once
// EXPECT_INPUT_ERROR(statement, field, substring): the statement throws moire::InputError whose
// field() is `field` and whose message contains `substring`.
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"

#define EXPECT_INPUT_ERROR(statement, expectedField, substring)                 \
  do {                                                                          \
    try {                                                                       \
      statement;                                                                \
      ADD_FAILURE() << "expected InputError from: " #statement;                 \
    } catch (const ::moire::InputError& e_) {                                   \
      EXPECT_EQ(e_.field(), std::string(expectedField)) << e_.what();           \
      EXPECT_NE(std::string(e_.what()).find(substring), std::string::npos)      \
          << "message \"" << e_.what() << "\" lacks \"" << (substring) << "\""; \
    }                                                                           \
  } while (0)
