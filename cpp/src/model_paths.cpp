// installed_model_path: where the installed robot descriptions are. Its own file, because its compile
// definitions hold paths of the configured install (a pip build's temporary prefix changes with every
// build): a new prefix recompiles this file alone, not the library.
#include <dlfcn.h>

#include <filesystem>
#include <string>
#include <system_error>

#include "natmotion/model/model.hpp"

namespace natmotion {

std::string installed_model_path(const std::string& file_name) {
    namespace fs = std::filesystem;
    // 1. Relative to the file this code was loaded from (libnatmotion.so, or the executable or module a
    //    static libnatmotion is linked into): works wherever the install prefix has been moved.
    fs::path beside_library;
    Dl_info info{};
    if (dladdr(reinterpret_cast<const void*>(&installed_model_path), &info) != 0 && info.dli_fname != nullptr) {
        std::error_code error;
        const fs::path library = fs::absolute(info.dli_fname, error);
        if (!error) beside_library = library.parent_path() / NATMOTION_MODELS_FROM_LIBDIR / file_name;
    }
    // 2. The install location chosen at configure time (a static library linked into an executable
    //    elsewhere); 3. the source tree (tests run from the build tree before installing).
    const fs::path candidates[] = {beside_library, fs::path(NATMOTION_MODELS_DIR) / file_name,
                                   fs::path(NATMOTION_SOURCE_MODELS_DIR) / file_name};
    for (const fs::path& candidate : candidates) {
        std::error_code error;
        if (!candidate.empty() && fs::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
    }
    // Not found: the first place looked, so that load_urdf_file's error names it.
    return (beside_library.empty() ? candidates[1] : beside_library).lexically_normal().string();
}

}  // namespace natmotion
