#pragma once
// Whole-file reading (gzip transparently) and atomic writing.
#include <string>
#include <utility>
#include <vector>

namespace posegeo {

// Reads a file whole; gzip data (by magic bytes) is inflated. Throws InputError
// naming the file when it cannot be read or is corrupt, or when what it holds
// while reading would pass memory_limit() (an input that never ends stops there).
std::string read_file(const std::string& path);
// The same for a text file: binary bytes are refused as they arrive (InputError
// "FILE:LINE: not a text file (byte 0x00)"), not after the whole read.
std::string read_text_file(const std::string& path);

// Writes `contents` to a temporary file beside `path`, then renames it over
// `path`: readers see the old file or the whole new one, never a part. A failure
// leaves any existing file untouched and throws InputError naming `path`.
// Symlinks, devices and FIFOs are handled as output_files.hpp says.
void write_file_atomic(const std::string& path, const std::string& contents);

// Several files published together: every temporary is written first, then all
// are renamed; a failure while writing leaves every existing file untouched.
void write_files_atomic(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace posegeo
