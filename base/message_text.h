// Error lines fit for a terminal, whatever input they echo.
#pragma once

#include <cstddef>
#include <string>

namespace gos {

// Every run of more than `max_word` characters without a space (a 1 MB name echoed back, a
// path made of thousands of '../') keeps its first 60 and last 20 characters around
// "...[N bytes]...", and newlines become spaces, so the message stays one readable line.
std::string ShortenForMessage(const std::string& message, size_t max_word = 240);

}  // namespace gos
