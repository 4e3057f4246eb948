#pragma once
// The output of batch (JSON Lines) with every "elapsed_ms" value cut out: the one field that
// differs from run to run, so files from different runs (threads, MPI ranks) compare equal
// (docs/mpi.md, "What the same output means").
#include <string>

namespace echoloc::testing {

inline std::string without_elapsed(std::string text) {
  const std::string key = "\"elapsed_ms\":";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + key.size())) {
    std::size_t end = at + key.size();
    while (end < text.size() && text[end] != ',' && text[end] != '}') ++end;
    text.erase(at + key.size(), end - at - key.size());
  }
  return text;
}

}  // namespace echoloc::testing
