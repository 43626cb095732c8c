#pragma once
// A file written whole or not at all: write_csv and the main job's report
// write through it, so that a full disk or a failing write is an error and
// never leaves a truncated file where a complete one was.

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace sloop {
namespace detail {

inline std::string errno_text(int e) { return std::error_code(e, std::generic_category()).message(); }

// A file written whole or not at all: the text goes to a temporary file in
// the target's folder (same file system, so the rename is atomic) that
// replaces the target only once every write, the flush and the close have
// succeeded. A target that exists and is not a regular file (a device such
// as /dev/full or /dev/stdout, a pipe) is written directly, still checked.
class replacing_file {
public:
    replacing_file(const std::string& path, const char* who) : who_(who), path_(path) {
        namespace fs = std::filesystem;
        std::error_code ec;
        fs::path target = path;
        if (fs::is_symlink(target, ec)) {
            const auto resolved = fs::weakly_canonical(target, ec);
            if (!ec) target = resolved;  // replace the file the link names, keep the link
        }
        const auto st = fs::status(target, ec);
        if (fs::is_directory(st)) throw std::runtime_error(std::string(who_) + ": '" + path_ + "' is a folder");
        if (fs::exists(st) && !fs::is_regular_file(st)) {
            file_ = std::fopen(target.string().c_str(), "wb");
            if (!file_) fail("cannot write", errno);
            return;
        }
        target_ = target;
        if (fs::exists(st)) {
            // A read-only file stays read-only (rename would replace it); a
            // writable one keeps its permissions.
            if ((st.permissions() & fs::perms::owner_write) == fs::perms::none)
                throw std::runtime_error(std::string(who_) + ": cannot write '" + path_ + "': the file is read-only");
            perms_ = st.permissions();
        }
        const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
        std::random_device rd;
        std::uniform_int_distribution<unsigned long long> any;
        for (int attempt = 0; attempt < 16 && !file_; ++attempt) {
            char suffix[24];
            std::snprintf(suffix, sizeof suffix, "%016llx", any(rd));
            // Appended piece by piece: g++ 12 reads "." + std::string&& as a
            // possibly overlapping copy (a false -Wrestrict at -O2).
            std::string name = ".";
            name.append(target.filename().string()).append(".tmp-").append(suffix);
            temp_ = folder / name;
            // "x": exclusive creation, so two writers never share a temporary file
            file_ = std::fopen(temp_.string().c_str(), "wbx");
            if (file_) break;
            const int err = errno;
            temp_.clear();  // not ours: never removed
            if (err != EEXIST) fail("cannot write", err, " (in folder '" + folder.string() + "')");
        }
        if (!file_) fail("cannot create a temporary file for", EEXIST);
    }
    replacing_file(const replacing_file&) = delete;
    replacing_file& operator=(const replacing_file&) = delete;
    ~replacing_file() { discard(); }

    void write(std::string_view s) {
        if (s.empty()) return;
        if (std::fwrite(s.data(), 1, s.size(), file_) != s.size()) fail("writing", errno);
    }

    void commit() {
        if (std::fflush(file_) != 0) fail("writing", errno);
        if (std::ferror(file_)) fail("writing", EIO);
        std::FILE* f = file_;
        file_ = nullptr;
        if (std::fclose(f) != 0) fail("closing", errno);
        if (temp_.empty()) return;
        std::error_code ec;
        if (perms_ != std::filesystem::perms::unknown) std::filesystem::permissions(temp_, perms_, ec);
        std::filesystem::rename(temp_, target_, ec);
        if (ec) fail("cannot replace", ec.value());
        temp_.clear();
    }

private:
    void discard() noexcept {
        if (file_) std::fclose(file_);
        file_ = nullptr;
        if (!temp_.empty()) {
            std::error_code ec;
            std::filesystem::remove(temp_, ec);
            temp_.clear();
        }
    }
    [[noreturn]] void fail(const char* what, int err, const std::string& more = {}) {
        const std::string m = std::string(who_) + ": " + what + " '" + path_ + "'" + more + ": " + errno_text(err);
        discard();
        throw std::runtime_error(m);
    }

    const char* who_;
    std::string path_;
    std::filesystem::path target_, temp_;
    std::filesystem::perms perms_ = std::filesystem::perms::unknown;
    std::FILE* file_ = nullptr;
};

// Text written whole or not at all (see replacing_file); who names the caller.
inline void write_text_file(const std::string& path, std::string_view text, const char* who) {
    replacing_file f(path, who);
    f.write(text);
    f.commit();
}

}  // namespace detail
}  // namespace sloop
