#pragma once
// Temporary files and folders of io::AtomicFile and io::OutputFolder.
//
// register_temporary(path): path is removed (recursively, for a folder) when
// the program is ended by SIGINT, SIGTERM or SIGHUP: a handler removes every
// registered path, then the signal takes its default course (the process
// ends by that signal). The handler is installed on the first registration
// for each of those signals whose disposition is still the default, so a
// program that ignores a signal (nohup) or handles it itself keeps doing so.
// Returns a slot for unregister_temporary(slot), which is called once the
// path is gone or has been moved into place.
//
// A SIGKILL runs no handler: temporaries carry the PID of their process in
// their name, and remove_stale_temporaries(dir, prefix) removes the entries
// of dir named prefix + PID whose process no longer exists.

#include <filesystem>
#include <string>
#include <string_view>

namespace cellstress::io::detail {

int register_temporary(const std::string& path);
void unregister_temporary(int slot);

// True when name is prefix followed by the decimal PID of a process that
// does not exist.
bool is_stale_temporary(std::string_view name, std::string_view prefix);
void remove_stale_temporaries(const std::filesystem::path& dir, std::string_view prefix);

}  // namespace cellstress::io::detail
