#include "gantryplan/core/AtomicFile.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace fs = std::filesystem;

namespace {
std::string systemMessage(int error) { return std::strerror(error); }

// What lies at `path` without following a symbolic link: nothing, a regular file, or something else.
enum class Node { Missing, Regular, Folder, Other };
Node nodeAt(const fs::path& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) return Node::Missing;
    if (S_ISREG(st.st_mode)) return Node::Regular;
    if (S_ISDIR(st.st_mode)) return Node::Folder;
    return Node::Other;
}

void requireReplaceable(const fs::path& path) {
    switch (nodeAt(path)) {
        case Node::Missing:
        case Node::Regular: return;
        case Node::Folder: throw InputError(path.string() + ": is a folder, expected a file name to write");
        case Node::Other:
            throw InputError(path.string() + ": is not a regular file (a device, FIFO, socket or symbolic link); refusing to replace it");
    }
}

}  // namespace

void createFolders(const fs::path& folder) {
    if (folder.empty()) return;
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw IoError(folder.string() + ": cannot create folder: " + ec.message());
}

namespace {
std::string tempSuffix() { return ".tmp." + std::to_string(::getpid()); }

// Writes and flushes `content` to a new file; removes it on failure.
void writeNewFile(const fs::path& path, const std::string& content, const fs::path& reported) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError(reported.string() + ": cannot write: " + systemMessage(errno));
    size_t done = 0;
    while (done < content.size()) {
        const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = errno;
            ::close(fd);
            ::unlink(path.c_str());
            throw IoError(reported.string() + ": write failed: " + systemMessage(error));
        }
        done += static_cast<size_t>(n);
    }
    if (::close(fd) != 0) {
        const int error = errno;
        ::unlink(path.c_str());
        throw IoError(reported.string() + ": write failed: " + systemMessage(error));
    }
}

void renameInto(const fs::path& from, const fs::path& to) {
    if (::rename(from.c_str(), to.c_str()) != 0) {
        const int error = errno;
        std::error_code ec;
        fs::remove_all(from, ec);
        throw IoError(to.string() + ": cannot replace: " + systemMessage(error));
    }
}

// "NAME.tmp.PID" of a process that no longer runs.
bool staleTemporary(const std::string& name, const std::string& base) {
    const std::string prefix = base + ".tmp.";
    if (name.rfind(prefix, 0) != 0) return false;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || !std::all_of(pid.begin(), pid.end(), ::isdigit) || pid.size() > 9) return false;
    const long p = std::stol(pid);
    return p != ::getpid() && ::kill(static_cast<pid_t>(p), 0) != 0 && errno == ESRCH;
}

// A killed writer's leftovers named after `bases` are removed. A set never holds a folder, so a
// folder inside a leftover is one of the user's that a killed swap had not moved back yet
// (swapInWithSharedFiles): it goes back beside the set first.
void removeStaleTemporaries(const fs::path& folder, const std::set<std::string>& bases) {
    std::error_code ec;
    const fs::path where = folder.empty() ? fs::path(".") : folder;
    for (fs::directory_iterator it(where, ec), end; !ec && it != end; it.increment(ec))
        for (const std::string& base : bases)
            if (staleTemporary(it->path().filename().string(), base)) {
                std::error_code ignored;
                for (fs::directory_iterator inner(it->path(), ignored), last; !ignored && inner != last;
                     inner.increment(ignored)) {
                    struct stat st {};
                    const fs::path back = where / base / inner->path().filename();
                    std::error_code missing;  // not the outer loop's code: an error there ends that loop
                    if (::lstat(inner->path().c_str(), &st) == 0 && S_ISDIR(st.st_mode) &&
                        !fs::exists(fs::symlink_status(back, missing)))
                        ::rename(inner->path().c_str(), back.c_str());
                }
                fs::remove_all(it->path(), ignored);
            }
}
}  // namespace

void writeFileAtomically(const fs::path& path, const std::string& content) {
    requireReplaceable(path);
    createFolders(path.parent_path());
    const fs::path temp = path.string() + tempSuffix();
    writeNewFile(temp, content, path);
    renameInto(temp, path);
}

namespace {
// Entries of `folder` other than `names`: regular files and symbolic links (what a hard link or
// a copied link can carry into another folder) and folders (moved back after the swap); nullopt
// when another kind (a device, a FIFO) is there.
struct SharedEntries {
    std::vector<fs::path> files, folders;
};
std::optional<SharedEntries> sharedEntries(const fs::path& folder, const std::set<std::string>& names) {
    SharedEntries out;
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        if (names.count(it->path().filename().string())) continue;
        struct stat st {};
        if (::lstat(it->path().c_str(), &st) != 0) return std::nullopt;
        if (S_ISDIR(st.st_mode))
            out.folders.push_back(it->path().filename());
        else if (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))
            out.files.push_back(it->path());
        else
            return std::nullopt;
    }
    if (ec) return std::nullopt;
    return out;
}

bool swapInWithSharedFiles(const fs::path& folder, const fs::path& parent, const std::string& folderName,
                           const std::vector<NamedFile>& files, const std::set<std::string>& names) {
    const std::optional<SharedEntries> shared = sharedEntries(folder, names);
    if (!shared) return false;
    const fs::path temp = (parent.empty() ? fs::path(".") : parent) / (folderName + tempSuffix());
    std::error_code ec;
    fs::remove_all(temp, ec);
    createFolders(temp);
    for (const fs::path& entry : shared->files) {
        const fs::path to = temp / entry.filename();
        const bool linked = fs::is_symlink(entry, ec) ? (fs::copy_symlink(entry, to, ec), !ec) : ::link(entry.c_str(), to.c_str()) == 0;
        if (!linked) {
            fs::remove_all(temp, ec);
            return false;
        }
    }
    for (const auto& [name, content] : files) writeNewFile(temp / name, content, folder / name);
    if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, folder.c_str(), RENAME_EXCHANGE) != 0) {
        fs::remove_all(temp, ec);
        return false;
    }
    // `temp` now holds the earlier folder: the user's folders move back (a kill before they do
    // leaves them to the next writer's removeStaleTemporaries), and so does a file made there
    // after it was listed.
    for (const fs::path& name : shared->folders) ::rename((temp / name).c_str(), (folder / name).c_str());
    for (fs::directory_iterator it(temp, ec), end; !ec && it != end; it.increment(ec)) {
        const fs::path name = it->path().filename();
        std::error_code exists;
        if (!names.count(name.string()) && !fs::exists(fs::symlink_status(folder / name, exists))) ::rename(it->path().c_str(), (folder / name).c_str());
    }
    fs::remove_all(temp, ec);
    return true;
}
}  // namespace

void writeFileSetAtomically(const fs::path& folder, const std::vector<NamedFile>& files, const std::string& lastFile) {
    std::set<std::string> names;
    for (const auto& [name, content] : files) names.insert(name);
    const fs::path parent = folder.parent_path();
    const std::string folderName = folder.filename().string();
    if (folderName.empty() || folderName == "." || folderName == "..")
        throw InputError(folder.string() + ": name the output folder itself (e.g. plan-out), not '" + folderName + "'");
    const Node node = nodeAt(folder);
    if (node == Node::Other) {
        // A symbolic link to a folder is followed: the set is written where it points.
        std::error_code ec;
        if (fs::is_symlink(folder, ec) && fs::is_directory(folder, ec)) return writeFileSetAtomically(fs::canonical(folder, ec), files, lastFile);
        throw InputError(folder.string() + (fs::is_symlink(folder, ec) ? ": is a symbolic link that leads to no folder" : ": is not a folder"));
    }
    if (node == Node::Regular) throw InputError(folder.string() + ": is a file, expected an output folder");
    createFolders(parent);
    removeStaleTemporaries(parent, {folderName});

    // Holds the folder only files a set of these names may hold (and temporaries)?
    bool onlyOurs = true;
    if (node == Node::Folder) {
        removeStaleTemporaries(folder, names);
        std::error_code ec;
        for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
            if (!names.count(it->path().filename().string()) || nodeAt(it->path()) != Node::Regular) onlyOurs = false;
        if (ec) throw IoError(folder.string() + ": cannot list folder: " + ec.message());
    }
    if (onlyOurs) {
        const fs::path temp = (parent.empty() ? fs::path(".") : parent) / (folderName + tempSuffix());
        std::error_code ec;
        fs::remove_all(temp, ec);
        createFolders(temp);
        for (const auto& [name, content] : files) writeNewFile(temp / name, content, folder / name);
        if (node == Node::Missing) {
            renameInto(temp, folder);
            return;
        }
        // Swap the complete new set in with one system call; then drop the old set.
        if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, folder.c_str(), RENAME_EXCHANGE) != 0) {
            const int error = errno;
            fs::remove_all(temp, ec);
            throw IoError(folder.string() + ": cannot replace the earlier outputs: " + systemMessage(error));
        }
        fs::remove_all(temp, ec);
        return;
    }
    // Other files share the folder. A new folder holding the new set and a hard link of each of
    // those files is swapped in with one system call, so the set still appears at once and the
    // other files stay as they were (the same files, not copies).
    if (swapInWithSharedFiles(folder, parent, folderName, files, names)) return;
    // A device or FIFO in the folder, or a file system without hard links: the last file goes
    // first and comes last, each file atomically.
    const fs::path last = folder / lastFile;
    requireReplaceable(last);
    for (const auto& [name, content] : files) requireReplaceable(folder / name);
    std::error_code ec;
    if (nodeAt(last) == Node::Regular && !fs::remove(last, ec))
        throw IoError(last.string() + ": cannot remove the earlier file: " + ec.message());
    for (const auto& [name, content] : files)
        if (name != lastFile) writeFileAtomically(folder / name, content);
    for (const auto& [name, content] : files)
        if (name == lastFile) writeFileAtomically(folder / name, content);
}

std::string readTextFile(const fs::path& path, std::uintmax_t maxBytes) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (errno == ENOENT || errno == ENOTDIR) throw InputError(path.string() + ": no such file");
        throw IoError(path.string() + ": cannot open: " + systemMessage(errno));
    }
    if (S_ISDIR(st.st_mode)) throw InputError(path.string() + ": is a folder, expected a file");
    if (!S_ISREG(st.st_mode)) throw InputError(path.string() + ": is not a regular file (a device, FIFO or socket)");
    if (static_cast<std::uintmax_t>(st.st_size) > maxBytes)
        throw InputError(path.string() + ": " + std::to_string(st.st_size) + " bytes, more than the " +
                         std::to_string(maxBytes) + " this reader accepts");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path.string() + ": cannot open: " + systemMessage(errno));
    std::string content(static_cast<size_t>(st.st_size), '\0');
    in.read(content.data(), static_cast<std::streamsize>(content.size()));
    if (!in && !in.eof()) throw IoError(path.string() + ": read failed");
    content.resize(static_cast<size_t>(in.gcount()));
    return content;
}

}  // namespace gantryplan
