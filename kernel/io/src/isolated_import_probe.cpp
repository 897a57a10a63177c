#include "isolated_import_probe.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <ccm/core/errors.hpp>
#include <cerrno>
#include <csignal>
#include <string>

namespace ccm::detail {

void probe_fbx_import_in_child(const std::filesystem::path& file, unsigned flags) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".fbx") return;
  const pid_t child = ::fork();
  if (child < 0) return;  // cannot isolate: the in-process read below is all there is
  if (child == 0) {
    // The child only reads: a crash must end it by its signal (not by a fuzzer's or a
    // sanitizer's handler inherited from the parent), and it must not run exit handlers.
    for (const int signal : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL})
      std::signal(signal, SIG_DFL);
    Assimp::Importer probe;
    probe.ReadFile(file.string(), flags);
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0)
    if (errno != EINTR) return;
  if (WIFSIGNALED(status))
    throw InputError(
        fmt::format("{}: Assimp crashed reading it (signal {}): the FBX file is malformed",
                    file.string(), WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(
        fmt::format("{}: Assimp failed abnormally reading it (exit {}): the FBX file "
                    "is malformed",
                    file.string(), WEXITSTATUS(status)));
}

}  // namespace ccm::detail
