// Outputs, children, signals, the reference cache and the config's nesting, each at its root:
// targets that are not regular files, a failure after the first move, staging on another file
// system, stale staging of a dead process, every terminating signal; children from an argument
// vector with their status, time limit and stderr; cache entries that lie; nesting bounded.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <thread>

#include "config/config.h"
#include "config/config_keys.h"
#include "core/fatal_signals.h"
#include "core/limits.h"
#include "core/output_set.h"
#include "core/process.h"
#include "helpers.h"
#include "render/job.h"
#include "report/reference_cache.h"
#include "scene/band_limit.h"
#include "technique/registry.h"

using namespace shadelab;
using test::errorOf;
namespace fs = std::filesystem;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A pid no process has now.
pid_t deadPid() {
  for (pid_t p = 4000000; p > 1000; p -= 7919)
    if (kill(p, 0) != 0 && errno == ESRCH) return p;
  return 0;
}

}  // namespace

TEST_CASE("outputs: a device or FIFO or socket or folder or symbolic link is never replaced - one line naming it") {
  const std::string dir = test::tmpDir("outputs-special");
  REQUIRE(mkfifo((dir + "/fifo.png").c_str(), 0644) == 0);
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", (dir + "/sock.png").c_str());
  REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  close(fd);
  fs::create_directory(dir + "/folder.png");
  test::writeFile(dir + "/target.png", "old");
  fs::create_symlink(dir + "/target.png", dir + "/link.png");
  CHECK(errorOf([&] { limits::checkOutputFile("/dev/null"); }) == "/dev/null: is a character device; an output replaces a regular file only (nothing was written)");
  CHECK(errorOf([&] { limits::checkOutputFile(dir + "/fifo.png"); }).find("is a FIFO") != std::string::npos);
  CHECK(errorOf([&] { limits::checkOutputFile(dir + "/sock.png"); }).find("is a socket") != std::string::npos);
  CHECK(errorOf([&] { limits::checkOutputFile(dir + "/folder.png"); }).find("is a folder") != std::string::npos);
  CHECK(errorOf([&] { limits::checkOutputFile(dir + "/link.png"); }).find("is a symbolic link") != std::string::npos);
  CHECK(errorOf([&] { limits::checkOutputFile(dir + "/target.png/x.png"); }).find("target.png is a file, not a folder") != std::string::npos);
  CHECK(errorOf([&] { limits::checkOutputFile(dir + "/new.png"); }).empty());
  CHECK(errorOf([&] { limits::checkOutputFile(dir + "/target.png"); }).empty());
  // Through a set: refused at stage(), and at commit() if it appeared meanwhile; nothing replaced.
  {
    OutputSet s(dir);
    CHECK(errorOf([&] { s.stage("fifo.png"); }).find("is a FIFO") != std::string::npos);
    test::writeFile(s.stage("later.png"), "new");
    REQUIRE(mkfifo((dir + "/later.png").c_str(), 0644) == 0);
    CHECK(errorOf([&] { s.commit(); }).find("later.png: is a FIFO") != std::string::npos);
  }
  CHECK(fs::is_fifo(dir + "/fifo.png"));
  CHECK(fs::is_fifo(dir + "/later.png"));
  CHECK(fs::is_symlink(dir + "/link.png"));
  CHECK(readAll(dir + "/target.png") == "old");
  // Inputs: a FIFO or a device is refused before it is opened (it would block or never end).
  CHECK(errorOf([&] { readImage(dir + "/fifo.png"); }).find("is a FIFO (a named pipe), not a file") != std::string::npos);
  CHECK(errorOf([&] { readImage("/dev/urandom"); }).find("/dev/urandom: is a character device, not a file") == 0);
  CHECK(errorOf([&] { limits::readDirsFile("/dev/zero"); }).find("/dev/zero: is a character device") == 0);
}

TEST_CASE("outputs: a move that fails after the first leaves every old output as it was") {
  const std::string dir = test::tmpDir("outputs-rollback");
  fs::create_directories(dir + "/out");
  for (const char* f : {"a.txt", "b.txt", "c.txt"}) test::writeFile(dir + "/out/" + std::string(f), "old");
  for (int failAfter : {0, 1, 2, 3}) {
    {
      OutputSet s(dir + "/out");
      for (const char* f : {"a.txt", "b.txt", "c.txt", "sub/d.txt"}) test::writeFile(s.stage(f), "new");
      s.failAfterMovesForTest(failAfter);
      const std::string e = errorOf([&] { s.commit(); });
      CHECK(e.find("the outputs are as they were") != std::string::npos);
    }
    for (const char* f : {"a.txt", "b.txt", "c.txt"}) CHECK(readAll(dir + "/out/" + std::string(f)) == "old");
    CHECK(!fs::exists(dir + "/out/sub"));  // neither the new file nor the folder made for it
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir + "/out")) left.push_back(e.path().filename().string());
    CHECK(left.size() == 3);  // no staging folder, no backup
  }
  // Without a failure: all new.
  {
    OutputSet s(dir + "/out");
    for (const char* f : {"a.txt", "b.txt"}) test::writeFile(s.stage(f), "new");
    CHECK(s.commit().size() == 2);
  }
  CHECK(readAll(dir + "/out/a.txt") == "new");
  CHECK(readAll(dir + "/out/c.txt") == "old");
}

// Errors about a staged file name it without the staging folder's name (cli): that path must
// be the target's, for a root that exists and for one made at commit.
TEST_CASE("outputs: a staged path less the staging folder's name is the target's path") {
  const std::string dir = test::tmpDir("outputs-mirror");
  fs::create_directories(dir + "/have");
  for (const std::string& root : {dir + "/have", dir + "/new/sub"}) {
    OutputSet s(root);
    const std::string staged = s.stage("img/a.png");
    const size_t at = staged.find("/.shadelab-staging-");
    REQUIRE(at != std::string::npos);
    const size_t end = staged.find('/', at + 1);
    CHECK(staged.substr(0, at) + staged.substr(end) == root + "/img/a.png");
    test::writeFile(staged, "x");
    CHECK(s.commit() == std::vector<std::string>{root + "/img/a.png"});
    CHECK(readAll(root + "/img/a.png") == "x");
  }
}

TEST_CASE("outputs: a target on another file system is staged there - the old output stays whole until the set is in") {
  // /dev/shm is a tmpfs on Linux: a link to it makes a subfolder of the output another file system.
  const std::string dir = test::tmpDir("outputs-otherfs");
  const std::string shm = "/dev/shm/shadelab-test-" + std::to_string(getpid());
  struct stat a {}, b {};
  if (!fs::is_directory("/dev/shm") || stat("/dev/shm", &a) != 0 || stat(dir.c_str(), &b) != 0 || a.st_dev == b.st_dev) {
    MESSAGE("no second file system at /dev/shm: the cross-file-system case is not run here");
    return;
  }
  fs::remove_all(shm);
  fs::create_directories(shm);
  fs::create_directories(dir + "/out");
  fs::create_directory_symlink(shm, dir + "/out/img");
  test::writeFile(dir + "/out/img/x.png", "old");
  test::writeFile(dir + "/out/report.txt", "old");
  {
    OutputSet s(dir + "/out");
    test::writeFile(s.stage("img/x.png"), "new");
    test::writeFile(s.stage("report.txt"), "new");
    s.failAfterMovesForTest(1);  // fails after the first move: both old
    CHECK(!errorOf([&] { s.commit(); }).empty());
  }
  CHECK(readAll(shm + "/x.png") == "old");
  CHECK(readAll(dir + "/out/report.txt") == "old");
  {
    OutputSet s(dir + "/out");
    test::writeFile(s.stage("img/x.png"), "new");
    test::writeFile(s.stage("report.txt"), "new");
    CHECK(s.commit().size() == 2);
  }
  CHECK(readAll(shm + "/x.png") == "new");
  CHECK(readAll(dir + "/out/report.txt") == "new");
  for (const std::string& d : {shm, dir + "/out"})
    for (const auto& e : fs::directory_iterator(d)) CHECK(e.path().filename().string().rfind(".shadelab", 0) != 0);
  fs::remove_all(shm);
}

TEST_CASE("outputs: every signal that ends the process removes its staging - a SIGKILLed run's staging goes at the next run") {
  for (int sig : {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGALRM, SIGUSR1, SIGUSR2, SIGPIPE, SIGXCPU, SIGVTALRM, SIGPROF, SIGRTMIN + 1}) {
    const std::string dir = test::tmpDir("outputs-signal");
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      signal(sig, SIG_DFL);  // as in shadelab (doctest handles some in this process)
      OutputSet s(dir + "/out");
      test::writeFile(s.stage("a.txt"), "a");
      test::writeFile(s.stage("sub/b.txt"), "b");
      raise(sig);
      _exit(0);  // not reached
    }
    int status = 0;
    waitpid(pid, &status, 0);
    CHECK_MESSAGE(WIFSIGNALED(status), "signal ", sig);
    CHECK_MESSAGE(WTERMSIG(status) == sig, "signal ", sig);
    CHECK_MESSAGE(fs::is_empty(dir), "signal ", sig, " left staging");
  }
  // SIGKILL cannot be caught: its staging (named by the dead pid) is removed by the next set
  // that stages beside it; a live process's staging is left alone.
  const std::string dir = test::tmpDir("outputs-stale");
  const pid_t dead = deadPid();
  REQUIRE(dead > 0);
  fs::create_directories(dir + "/.shadelab-staging-" + std::to_string(dead) + "-0badf00d/img");
  test::writeFile(dir + "/.shadelab-staging-" + std::to_string(dead) + "-0badf00d/img/a.png", "x");
  test::writeFile(dir + "/.x.partial." + std::to_string(dead) + ".3.png", "x");
  fs::create_directories(dir + "/.shadelab-staging-" + std::to_string(getppid()) + "-0badf00d");
  {
    OutputSet s(dir);
    test::writeFile(s.stage("new.txt"), "n");
    s.commit();
  }
  CHECK(!fs::exists(dir + "/.shadelab-staging-" + std::to_string(dead) + "-0badf00d"));
  CHECK(!fs::exists(dir + "/.x.partial." + std::to_string(dead) + ".3.png"));
  CHECK(fs::exists(dir + "/.shadelab-staging-" + std::to_string(getppid()) + "-0badf00d"));
}

TEST_CASE("outputs: a stop signal's cleanup waits for a gated writer's file in flight - no gate opens after it began") {
  const std::string dir = test::tmpDir("outputs-gate");
  int result[2];
  REQUIRE(pipe(result) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    close(result[0]);
    signal(SIGTERM, SIG_DFL);
    OutputSet s(dir + "/out");
    test::writeFile(s.stage("first.txt"), "f");  // the staging folder, watched
    std::atomic<int> inside{0}, go{0};
    std::thread a([&] {  // a file in flight when the signal comes
      fatal::blockInThisThread();
      {
        const fatal::WriteGate gate;
        inside = 1;
        while (!go) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        test::writeFile(s.stage("a.txt"), "a");
      }
      for (;;) pause();
    });
    while (!inside) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    kill(getpid(), SIGTERM);  // taken by this thread: the cleanup waits for a's file
    std::thread b([&] {  // a file that would start after the cleanup began
      fatal::blockInThisThread();
      const fatal::WriteGate gate;
      const char c = gate.open() ? 'o' : 'c';
      (void)!write(result[1], &c, 1);
    });
    b.join();
    go = 1;  // a writes its file; its gate's end hands the signal back: the cleanup, then death
    for (;;) pause();
  }
  close(result[1]);
  char c = 0;
  const ssize_t n = read(result[0], &c, 1);
  close(result[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK_MESSAGE(n == 1, "the process died before its writer's file ended");
  CHECK_MESSAGE(c == 'c', "a gate opened after the cleanup began");
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);
  CHECK_MESSAGE(fs::is_empty(dir), "the writer's file left staging");
}

TEST_CASE("children: an argument vector reaches the child as given - status and signal and time limit and stderr's last line") {
  // Quotes, ';', '$()', spaces and a newline: one argument, never parsed by a shell.
  const std::string odd = "a'b\";c $(touch pwned) `id` d\ne";
  const std::string dir = test::tmpDir("children");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const ChildResult echo = runChild({"/bin/sh", "-c", "printf '%s' \"$1\" >&2", "sh", odd});
  CHECK(echo.ok());
  CHECK(echo.stderrText == odd);
  CHECK(!fs::exists(dir + "/pwned"));
  const ChildResult three = runChild({"/bin/sh", "-c", "echo first >&2; echo 'OSError: [Errno 28] No space left on device' >&2; echo >&2; exit 3"});
  CHECK(three.exitCode == 3);
  CHECK(three.status() == "exited with status 3");
  CHECK(three.lastErrorLine() == "OSError: [Errno 28] No space left on device");
  const ChildResult term = runChild({"/bin/sh", "-c", "kill -TERM $$"});
  CHECK(term.signal == SIGTERM);
  CHECK(term.status().find("was killed by signal 15") == 0);
  const ChildResult slow = runChild({"/bin/sleep", "30"}, ChildOptions{0.3});
  CHECK(slow.timedOut);
  CHECK(slow.wallMs < 5000);
  CHECK(slow.status() == "ran past its 0.3 s limit and was killed");
  CHECK(errorOf([&] { runChild({"/nonexistent/program"}); }).find("/nonexistent/program: cannot start (") == 0);
  fs::current_path(cwd);
}

TEST_CASE("reference cache: the key changes with every parameter of every light kind and its emission") {
  const Environment env = makeEnvironment(Image(8, 4, glm::vec3(0.0f)), 0, 0, "black");
  RenderJob job;
  job.technique = &findTechnique("lambert");  // it shades every kind
  job.params = ParamValues(job.technique->params);
  job.env = &env;
  for (const LightKindSpec* k : lightKinds()) {
    job.lights = {exampleLight(k->kind)};
    const std::string key = report::referenceKey(job);
    std::vector<Light> changed;
    for (const LightParam& p : k->params) {
      Light L = job.lights[0];
      if (p.type == LightParam::Type::Points) L.vertices[0] += glm::vec3(0.01f);
      else if (p.type == LightParam::Type::Flag) p.setFlag(L, !p.flag(L));
      else p.floats(L)[0] += 0.01f;
      changed.push_back(L);
    }
    changed.push_back(job.lights[0]);
    changed.back().emission *= 1.01f;
    for (const Light& L : changed) {
      CAPTURE(std::string(k->name));
      RenderJob other = job;
      other.lights = {L};
      CHECK(report::referenceKey(other) != key);
    }
  }
}

// A value of row k other than its default, as TOML, by its type; "" for a type this has none for.
std::string otherValue(const ConfigKey& k, const std::string& otherFile) {
  switch (k.type) {
    case ConfigKeyType::Integer:
    case ConfigKeyType::Number: {
      const double d = k.def.empty() ? k.min : std::stod(k.def), v = d + 1 <= k.max ? d + 1 : d - 1;
      return k.type == ConfigKeyType::Integer ? std::to_string(int(v)) : std::to_string(v);
    }
    case ConfigKeyType::Bool: return k.def == "true" ? "false" : "true";
    case ConfigKeyType::Point:
    case ConfigKeyType::Vector: return "[0.3, 0.7, 2.1]";
    case ConfigKeyType::Path: return "\"" + otherFile + "\"";
    default: return "";
  }
}

TEST_CASE("reference cache: the key changes with every config key a job holds - the rest say why not") {
  const std::string dir = test::tmpDir("refkey-config");
  Image a(16, 8, glm::vec3(0.5f)), b(16, 8, glm::vec3(0.25f));
  writeExr(a, dir + "/a.exr"), writeExr(b, dir + "/b.exr");
  const std::string path = test::writeFile(dir + "/c.toml", "[environment]\nfile = \"a.exr\"\n[technique]\nname = \"lambert\"\n");
  const Technique& t = findTechnique("lambert");
  auto key = [&](const std::vector<std::string>& overrides) {
    const LabConfig c = loadConfig(path, overrides, registryCatalog());
    const Environment env = loadEnvironment(c.environment);
    return report::referenceKey(jobFromConfig(c, t, env));
  };
  // Choices, and keys that change a frame only beside another: the overrides under which the
  // key is set (first) and the key's own override (last).
  const std::map<std::string, std::vector<std::string>> special{
      {"scene.object", {"scene.object = \"torus\""}},
      {"environment.sh_window", {"environment.sh_order = 2", "environment.sh_window = \"hann\""}}};
  int read = 0;
  for (const ConfigKey& k : configKeys()) {
    CAPTURE(k.key);
    CHECK(bool(k.jobValue) != !k.notInJob.empty());  // read by a job, or a reason why not
    if (!k.jobValue) continue;
    ++read;
    std::vector<std::string> mine;
    if (auto it = special.find(k.key); it != special.end()) mine = it->second;
    else {
      const std::string v = otherValue(k, dir + "/b.exr");
      REQUIRE_MESSAGE(!v.empty(), "no other value for " << k.key << " in this test: add it to `special`");
      mine = {k.key + " = " + v};
    }
    // Under some object: a scene.<object> key changes only the frames of that object.
    bool changed = false;
    for (const char* object : {"sphere", "plane", "torus"}) {
      std::vector<std::string> base{std::string("scene.object = \"") + object + "\""};
      base.insert(base.end(), mine.begin(), mine.end() - 1);
      std::vector<std::string> other = base;
      other.push_back(mine.back());
      changed = changed || key(base) != key(other);
    }
    CHECK(changed);
  }
  CHECK(read > 10);
}

TEST_CASE("reference cache: an entry that lies about its size or key or values is discarded and rendered again - a FIFO is never opened") {
  const std::string dir = test::tmpDir("refcache");
  report::CachedReference r{Image(8, 4, glm::vec3(0.5f)), Image(8, 4, glm::vec3(0.25f)), 12.5};
  report::writeCachedReference(dir, "lambert-0123", r);
  const auto hit = report::readCachedReference(dir, "lambert-0123", 8, 4);
  REQUIRE(hit);
  CHECK(hit->reference.at(3, 2) == glm::vec3(0.5f));
  CHECK(hit->check.at(7, 3) == glm::vec3(0.25f));
  CHECK(hit->renderMs == 12.5);
  CHECK(!report::readCachedReference(dir, "lambert-9999", 8, 4));  // a miss: no file
  const std::string file = dir + "/lambert-0123.ref";
  const std::string good = readAll(file);
  auto damaged = [&](const std::string& bytes) {
    test::writeFile(file, bytes);
    const bool missed = !report::readCachedReference(dir, "lambert-0123", 8, 4);
    return missed && !fs::exists(file);  // discarded
  };
  // A header claiming 16384^2 (6.4 GB before): refused from the header against the file's size.
  std::string huge = good;
  const int32_t big = 16384;
  std::memcpy(huge.data() + 8, &big, 4), std::memcpy(huge.data() + 12, &big, 4);
  CHECK(damaged(huge));
  CHECK(damaged(good.substr(0, good.size() - 5)));  // truncated
  CHECK(damaged(good + "extra"));
  std::string nan = good;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan.data() + good.size() - 4, &q, 4);
  CHECK(damaged(nan));
  std::string other = good;
  other[good.find("lambert-0123") + 11] = '4';  // the key it claims
  CHECK(damaged(other));
  CHECK(damaged("SLREF002 an entry of the older format"));
  CHECK(damaged(""));
  CHECK(!report::readCachedReference(dir, "lambert-0123", 16, 8));  // another frame size
  // A FIFO where an entry should be: not opened (it would block), discarded.
  REQUIRE(mkfifo(file.c_str(), 0644) == 0);
  CHECK(!report::readCachedReference(dir, "lambert-0123", 8, 4));
  CHECK(!fs::exists(file));
}

TEST_CASE("config: nesting deeper than 64 levels is refused at its line and column - the parser recurses") {
  const std::string dir = test::tmpDir("config-nesting");
  const std::string base = "[environment]\nfile = \"env.exr\"\n[technique]\nname = \"lambert\"\n";
  auto errorFor = [&](const std::string& name, const std::string& text) {
    const std::string p = test::writeFile(dir + "/" + name + ".toml", text);
    return errorOf([&] { loadConfig(p, {}, registryCatalog()); });
  };
  const int n = 200000;  // within the 1 MiB limit
  CHECK(errorFor("arrays", base + "x = " + std::string(n, '[') + std::string(n, ']') + "\n").find(":5:69: nested deeper than 64 levels") != std::string::npos);
  std::string inl = base + "x = ";
  for (int i = 0; i < n / 4; ++i) inl += "{a=";
  CHECK(errorFor("inline", inl + "1" + std::string(n / 4, '}') + "\n").find("nested deeper than 64") != std::string::npos);
  std::string dotted = base + "x";
  for (int i = 0; i < n; ++i) dotted += ".a";
  CHECK(errorFor("dotted", dotted + " = 1\n").find(":5:130: nested deeper") != std::string::npos);
  std::string header = base + "[x";
  for (int i = 0; i < n; ++i) header += ".a";
  CHECK(errorFor("header", header + "]\n").find("nested deeper") != std::string::npos);
  // Brackets inside strings and comments do not count; real nesting of a few levels parses.
  const std::string fine = base + "# [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\n[lesson]\ntitle = \"" +
                           std::string(100, '[') + "\"\ncaption = '''" + std::string(100, '{') + "'''\n";
  CHECK(errorFor("fine", fine).find("nested") == std::string::npos);
  // --set is bounded the same way, named as the flag.
  const std::string p = test::writeFile(dir + "/ok.toml", base);
  CHECK(errorOf([&] { loadConfig(p, {"x = " + std::string(2000, '[') + std::string(2000, ']')}, registryCatalog()); })
            .find("--set x = [[[") == 0);
}
