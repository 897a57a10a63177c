// tetrahedralise_keeping_surface(): TetGen as a child process (tetgen_mesher.hpp).
#include "tetgen_mesher.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ccm/validators/elastic_reference.hpp>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

extern char** environ;

namespace ccm::validators::detail {
namespace {

namespace fs = std::filesystem;

// A private folder under the system's temporary directory, removed on every way out.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "ccm-tetgen-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw ReferenceError("elastic reference: cannot create a temporary folder for TetGen");
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string last_lines(const fs::path& log, std::size_t count) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  std::string out;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i)
    out += (out.empty() ? "" : " / ") + lines[i];
  return out;
}

// Runs `argv` (absolute paths only) with its output in `log`; returns its wait status, or
// -1 if it could not be started. Polls `check_stop` while it runs; if that throws, the child
// is killed and reaped first.
int run_child(const std::vector<std::string>& argv, const fs::path& log,
              const std::function<void()>& check_stop) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  try {
    for (auto pause = std::chrono::microseconds(200);;) {
      const pid_t done = ::waitpid(pid, &status, WNOHANG);
      if (done == pid) return status;
      if (done < 0 && errno != EINTR) return -1;
      if (check_stop) check_stop();
      std::this_thread::sleep_for(pause);
      pause = std::min(pause * 2, std::chrono::microseconds(5000));
    }
  } catch (...) {
    ::kill(pid, SIGKILL);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    throw;
  }
}

}  // namespace

TetMesh tetrahedralise_keeping_surface(const Mesh& surface, const TetgenOptions& options,
                                       const std::string& name,
                                       const std::function<void()>& check_stop) {
  const TemporaryFolder folder;
  const fs::path input = folder.path() / "surface.off";
  {
    std::ofstream out(input);
    out.precision(17);
    out << "OFF\n" << surface.vertex_count() << ' ' << surface.triangles.size() << " 0\n";
    for (const Vec3& p : surface.positions) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    for (const Triangle& t : surface.triangles)
      out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    if (!out)
      throw ReferenceError(fmt::format("{}: elastic reference: cannot write TetGen's input", name));
  }
  // -p: the input is a closed surface (PLC); -Y: no Steiner points on it; -q: quality;
  // -a: volume bound; -z: indices from 0; -Q: quiet (errors still printed).
  std::string switches = fmt::format("-pYzQq{}", options.radius_edge_ratio);
  if (options.max_volume > 0.0) switches += fmt::format("a{:.6g}", options.max_volume);
  const fs::path log = folder.path() / "tetgen.log";
  const int status = run_child({"tetgen", switches, input.string()}, log, check_stop);
  if (status == -1)
    throw ReferenceError(fmt::format(
        "{}: elastic reference: TetGen could not be started (is Debian's `tetgen` installed? "
        "scripts/install-deps.sh installs it)",
        name));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
      !fs::exists(folder.path() / "surface.1.ele")) {
    const std::string how = WIFSIGNALED(status)
                                ? fmt::format("died on signal {}", WTERMSIG(status))
                                : fmt::format("exited with {}", WEXITSTATUS(status));
    throw ReferenceError(fmt::format("{}: elastic reference: TetGen {} on the bind surface ({})",
                                     name, how, last_lines(log, 2)));
  }

  TetMesh out;
  {
    std::ifstream nodes(folder.path() / "surface.1.node");
    std::size_t count = 0;
    int dimension = 0, attributes = 0, markers = 0;
    nodes >> count >> dimension >> attributes >> markers;
    out.vertices.resize(count);
    for (std::size_t i = 0; i < count && nodes; ++i) {
      std::size_t index = 0;
      nodes >> index >> out.vertices[i].x() >> out.vertices[i].y() >> out.vertices[i].z();
      for (int k = 0; k < attributes + markers; ++k) {
        double ignored;
        nodes >> ignored;
      }
      if (index != i)
        throw ReferenceError(
            fmt::format("{}: elastic reference: TetGen's nodes are out of order", name));
    }
    if (!nodes || dimension != 3)
      throw ReferenceError(fmt::format("{}: elastic reference: cannot read TetGen's nodes", name));
  }
  {
    std::ifstream elements(folder.path() / "surface.1.ele");
    std::size_t count = 0;
    int corners = 0, attributes = 0;
    elements >> count >> corners >> attributes;
    if (corners != 4)
      throw ReferenceError(
          fmt::format("{}: elastic reference: TetGen wrote {}-node tets", name, corners));
    out.tets.resize(count);
    for (std::size_t i = 0; i < count && elements; ++i) {
      std::size_t index = 0;
      elements >> index;
      for (auto& v : out.tets[i]) elements >> v;
      for (int k = 0; k < attributes; ++k) {
        double ignored;
        elements >> ignored;
      }
    }
    if (!elements)
      throw ReferenceError(fmt::format("{}: elastic reference: cannot read TetGen's tets", name));
  }
  // The promise of -Y: the surface's vertices first, unmoved.
  if (out.vertices.size() < surface.vertex_count())
    throw ReferenceError(
        fmt::format("{}: elastic reference: TetGen dropped surface vertices "
                    "(duplicate vertices in the bind mesh?)",
                    name));
  for (std::size_t v = 0; v < surface.vertex_count(); ++v)
    if ((out.vertices[v] - surface.positions[v]).norm() >
        1e-12 * (1.0 + surface.positions[v].norm()))
      throw ReferenceError(
          fmt::format("{}: elastic reference: TetGen moved surface vertex {}", name, v));
  for (auto& t : out.tets) {
    for (const std::uint32_t v : t)
      if (v >= out.vertices.size())
        throw ReferenceError(
            fmt::format("{}: elastic reference: TetGen's tets name a missing node", name));
    const Vec3& a = out.vertices[t[0]];
    const double volume =
        (out.vertices[t[1]] - a).cross(out.vertices[t[2]] - a).dot(out.vertices[t[3]] - a);
    if (volume < 0.0) std::swap(t[2], t[3]);
  }
  if (out.tets.empty())
    throw ReferenceError(
        fmt::format("{}: elastic reference: TetGen produced no tetrahedron", name));
  return out;
}

}  // namespace ccm::validators::detail
