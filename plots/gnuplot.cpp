#include "plots/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace mm::plots {

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out + "'";
}

namespace {
// Runs argv[0] (no shell) in directory dir, stderr and stdout to err_path; returns the exit status.
int spawn_wait(const std::vector<std::string>& args, const std::string& dir, const std::string& err_path) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());  // glibc ≥ 2.29
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

bool gnuplot_available() {
  const auto tmp = std::filesystem::temp_directory_path();
  return spawn_wait({MAPMAKER_GNUPLOT, "--version"}, tmp.string(), "/dev/null") == 0;
}

void run_gnuplot(const std::string& script_path, const std::string& script) {
  namespace fs = std::filesystem;
  {
    std::ofstream out(script_path);
    out << script;
    if (!out) throw std::runtime_error(script_path + ": cannot write gnuplot script");
  }
  const fs::path p = fs::absolute(script_path);
  const std::string err = p.string() + ".log";
  const int status = spawn_wait({MAPMAKER_GNUPLOT, p.filename().string()}, p.parent_path().string(), err);
  std::ifstream log(err);
  std::stringstream msg;
  msg << log.rdbuf();
  std::error_code ec;
  fs::remove(err, ec);
  if (status != 0)
    throw std::runtime_error("gnuplot failed on " + script_path + " (status " + std::to_string(status) +
                             "): " + msg.str());
}

std::string convergence_script(const std::string& png_name, const std::string& title, const std::string& history_tsv,
                               const std::vector<std::pair<int, std::string>>& runs) {
  std::ostringstream s;
  s << "set encoding utf8\n"
    << "set terminal pngcairo size 1000," << 560 + 18 * runs.size() << " enhanced font 'Sans,11'\n"
    << "set output " << quote(png_name) << "\n"
    << "set title " << quote(title) << " noenhanced\n"
    << "set xlabel 'iteration'\n"
    << "set ylabel '‖b − A x_i‖ / ‖b‖'\n"
    << "set logscale y\n"
    << "set format y '10^{%T}'\n"
    << "set grid\n"
    << "set key outside below Left reverse noenhanced\n"
    << "set datafile separator '\\t'\n";
  if (runs.empty()) {
    s << "set label 'no runs' at graph 0.5, graph 0.5 center\nplot NaN notitle\n";
    return s.str();
  }
  s << "plot ";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k) s << ", \\\n     ";
    s << quote(history_tsv) << " skip 1 using 2:($1 == " << runs[k].first << " ? $3 : NaN) with lines lw 2 title "
      << quote(runs[k].second);
  }
  s << "\n";
  return s.str();
}

std::string spectrum_script(const std::string& png_name, const std::string& title, const std::string& spectrum_tsv,
                            const std::vector<std::pair<int, std::string>>& runs) {
  std::ostringstream s;
  s << "set encoding utf8\n"
    << "set terminal pngcairo size 1000,"
    << 250 + 60 * runs.size() << " enhanced font 'Sans,11'\n"
    << "set output " << quote(png_name) << "\n"
    << "set title " << quote(title) << " noenhanced\n"
    << "set xlabel 'eigenvalue (Ritz values of M A)'\n"
    << "set logscale x\nset format x '10^{%T}'\nset grid x\n"
    << "set ytics ('' 0)\nunset ytics\nset yrange [0:" << runs.size() + 1 << "]\n"
    << "set key outside below noenhanced\n"
    << "set datafile separator '\\t'\n";
  if (runs.empty()) return s.str() + "plot NaN notitle\n";
  s << "plot ";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k) s << ", \\\n     ";
    s << quote(spectrum_tsv) << " skip 1 using 4:($1 == " << runs[k].first << " ? " << k + 1
      << " : NaN) with points pt 7 ps 0.8 title " << quote(runs[k].second);
  }
  s << "\n";
  return s.str();
}

}  // namespace mm::plots
