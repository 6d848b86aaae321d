#pragma once
// Files as the project reads and writes them: whole, bounded, and never half-written.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gantryplan {

// Writes `content` to a temporary file beside `path`, then renames it over `path`, so readers
// never see a half-written file. Creates missing parent folders. `path` must be missing or a
// regular file: a folder, device, FIFO or symbolic link there is refused (InputError), never
// replaced. Failures of the file system are IoError naming the path.
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

// A set of files that belong together (a plan's outputs), written so that a reader never sees a
// folder that mixes two sets: into a fresh folder renamed into place when `folder` is missing,
// and otherwise swapped in for it with one system call (renameat2 exchange). Files of the user's
// in the folder go into the new one as hard links (the same files: their content, times and
// owner stay) and files made there meanwhile are moved back. Only when the folder holds what a
// hard link cannot carry (a sub-folder, a device) or the file system has no hard links is each
// file written atomically with `lastFile` removed first and written last, so its presence still
// means a complete set. Leftover temporaries of earlier runs that were killed are removed. A
// symbolic link to a folder is followed.
using NamedFile = std::pair<std::string, std::string>;  // file name, content
void writeFileSetAtomically(const std::filesystem::path& folder, const std::vector<NamedFile>& files,
                            const std::string& lastFile);

// Creates `folder` and its missing parents; IoError naming it when the file system refuses (a
// parent that is a file, no permission). Nothing to do for an empty path.
void createFolders(const std::filesystem::path& folder);

// Whole regular file as a string. Missing files, folders, devices, FIFOs and files larger than
// `maxBytes` are an InputError naming the file (so /dev/zero or a FIFO never hangs a reader).
inline constexpr std::uintmax_t kDefaultMaxReadBytes = std::uintmax_t{1} << 30;  // 1 GiB
std::string readTextFile(const std::filesystem::path& path, std::uintmax_t maxBytes = kDefaultMaxReadBytes);

}  // namespace gantryplan
