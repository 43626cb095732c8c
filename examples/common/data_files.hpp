#pragma once
// Where the examples find the real data sets (data/ of the repository by
// default, see data/README.md), and one way to fail when a file is missing:
// a line that names the file and how to point at another folder, exit code 2.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace paper {

// `--data DIR` anywhere on the command line, else the folder configured at
// build time (SLOOP_DATA_DIR).
inline std::string data_dir(int argc, char** argv) {
    for (int i = 1; i + 1 < argc; ++i)
        if (std::string(argv[i]) == "--data") return argv[i + 1];
    return SLOOP_DATA_DIR;
}

// The path of `rel` under `dir`; exits with code 2 when it is not a readable file.
inline std::string require_data_file(const std::string& dir, const std::string& rel, const char* program) {
    const std::string path = dir + "/" + rel;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        std::fprintf(stderr,
                     "%s: data file '%s' not found (the repository ships it in data/%s; pass --data DIR or "
                     "configure with -DSLOOP_DATA_DIR=DIR)\n",
                     program, path.c_str(), rel.c_str());
        std::exit(2);
    }
    return path;
}

}  // namespace paper
