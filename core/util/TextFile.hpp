// SPDX-License-Identifier: Apache-2.0
#pragma once
// Whole text files as the data files need them: read with a size bound (a file far larger
// than any real one is refused before it is read), and written atomically (a temporary file,
// on disk by fsync, renamed over the target: a crash or a power cut leaves the old file or
// the new one whole, never a part).
#include <algorithm>
#include <cstddef>
#include <fstream>
#include <string>

namespace wb::util {

/// The file's bytes; throws ErrorT(path, "", reason) when it cannot be opened or is larger
/// than `maxBytes` ("larger than N MB: not a <what>").
template <class ErrorT>
std::string readTextFile(const std::string& path, std::size_t maxBytes, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ErrorT(path, "", "cannot open the file");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg()));
  if (size > maxBytes) throw ErrorT(path, "", "larger than " + std::to_string(maxBytes >> 20) + " MB: not " + what);
  in.seekg(0);
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  return text;
}

/// Write `text` to `path` atomically; false and `error` ("<path>: <what failed> (<errno text>)").
[[nodiscard]] bool writeFileAtomically(const std::string& path, const std::string& text, std::string& error);

}  // namespace wb::util
