#pragma once
// Whole text files in and out, with errors that name the file (InputError: the user's).
#include <filesystem>
#include <string>
#include <string_view>

namespace swarmform::support {

// Reads a whole text file; `what` names it in the error when it is missing or unreadable.
std::string read_text_file(const std::string& path, std::string_view what);
// Writes `text` to `path`, replacing it; InputError "PATH: cannot write (reason)" on failure
// (a file left half written then is the caller's to judge: use write_file_atomic for files a
// later run trusts).
void write_text_file(const std::filesystem::path& path, std::string_view text);
// Writes `text` to PATH.tmp, flushes it to the disk and renames it over `path`: `path` holds
// either its old content or all of `text`, never a part, even when the process is killed or
// the disk is full (docs/reliability.md). InputError "PATH: cannot write (reason)" on failure,
// and PATH.tmp is removed.
void write_file_atomic(const std::filesystem::path& path, std::string_view text);
// Writes all of `text` to the open descriptor `fd` (retrying short writes); false with errno
// set when the disk is full or the write fails otherwise.
bool write_all(int fd, std::string_view text);

}  // namespace swarmform::support
