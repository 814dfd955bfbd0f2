#include "server/report/plots.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace psplab {
namespace {

namespace fs = std::filesystem;

/// Quotes a path for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void write_data(const fs::path& file, const std::vector<std::string>& columns,
                const std::vector<std::vector<double>>& rows) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << "#";
  for (const std::string& c : columns) out << ' ' << c;
  out << '\n';
  char buffer[32];
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::snprintf(buffer, sizeof buffer, "%.7g", row[i]);
      out << (i ? " " : "") << buffer;
    }
    out << '\n';
  }
}

void write_trace(const fs::path& file, const std::vector<TracePoint>& trace) {
  std::vector<std::vector<double>> rows;
  for (const TracePoint& p : trace) {
    std::vector<double> r{p.time};
    for (const Vec3* v : {&p.tool_desired, &p.tool})
      for (int i = 0; i < 3; ++i) r.push_back(1e3 * (*v)[i]);
    r.push_back(1e6 * p.tool_error);
    for (int i = 0; i < 3; ++i) r.push_back(p.angle_desired[i]);
    for (int i = 0; i < 3; ++i) r.push_back(p.angle[i]);
    for (int i = 0; i < 3; ++i) r.push_back(1e3 * p.angle_error[i]);
    for (int i = 0; i < 3; ++i) r.push_back(p.torque[i]);
    for (int i = 0; i < 3; ++i) r.push_back(p.rules[i]);
    rows.push_back(std::move(r));
  }
  write_data(file, {"t_s",     "xd_mm",  "yd_mm",  "zd_mm", "x_mm", "y_mm", "z_mm",    "err_um",
                    "thref1",  "thref2", "thref3", "th1",   "th2",  "th3",  "e1_mrad", "e2_mrad",
                    "e3_mrad", "tau1",   "tau2",   "tau3",  "R1",   "R2",   "R3"},
             rows);
}

std::string plot(const fs::path& dir, const std::string& name, int width, int height, const std::string& body) {
  const std::string svg = "figures/" + name + ".svg", script = "figures/" + name + ".gp";
  fs::create_directories(dir / "figures");
  {
    std::ofstream out(dir / script);
    if (!out) throw std::runtime_error("cannot write " + (dir / script).string());
    out << "# " << name << ": written by psplab report; rerun from the report's folder with `gnuplot " << script
        << "`.\n"
        << "set terminal svg size " << width << "," << height << " font 'Helvetica,12' background rgb 'white'\n"
        << "set output '" << svg << "'\n"
        << "set grid lc rgb '#dddddd'\nset key noautotitle\n"
        << "set linetype 1 lc rgb '#1f77b4' lw 1.5\nset linetype 2 lc rgb '#d62728' lw 1.5\n"
        << "set linetype 3 lc rgb '#2ca02c' lw 1.5\nset linetype 4 lc rgb '#9467bd' lw 1.5\n"
        << body << (body.empty() || body.back() == '\n' ? "" : "\n") << "unset output\n";
  }
  fs::remove(dir / svg);
  const std::string command = "cd " + shell_quote(dir.string()) + " && gnuplot " + shell_quote(script) + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run gnuplot");
  std::string messages;
  std::array<char, 512> buffer;
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) messages.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (status != 0 || !fs::exists(dir / svg) || fs::file_size(dir / svg) < 200)
    throw std::runtime_error("gnuplot failed on " + (dir / script).string() + ": " + messages);
  return svg;
}

std::string gnuplot_version() {
  FILE* pipe = ::popen("gnuplot --version 2>/dev/null", "r");
  if (!pipe) return "";
  std::array<char, 128> buffer{};
  const std::size_t n = std::fread(buffer.data(), 1, buffer.size() - 1, pipe);
  ::pclose(pipe);
  std::string v(buffer.data(), n);
  while (!v.empty() && (v.back() == '\n' || v.back() == '\r')) v.pop_back();
  return v;
}

std::string angle_panel(const std::string& file, const std::string& title, const std::string& range) {
  return "set title '" + title + "'\nset xlabel 't [s]'\nset ylabel 'motor angle [rad]'\n" + range +
         "plot for [j=1:3] '" + file + "' u 1:(column(8+j)) w l lt j dt 2 title sprintf('Θ_{ref,%d}', j), " +
         "for [j=1:3] '" + file + "' u 1:(column(11+j)) w l lt j title sprintf('Θ_%d', j)\n";
}

std::string error_panel(const std::string& file, const std::string& title) {
  return "set title '" + title +
         "'\nset xlabel 't [s]'\nset ylabel 'e = Θ_{ref} − Θ [mrad]'\nset xrange [*:*]\n"
         "plot for [j=1:3] '" +
         file + "' u 1:(column(14+j)) w l lt j title sprintf('joint %d', j)\n";
}

std::string path_panel(const std::string& file, const std::string& title) {
  return "set title '" + title +
         "'\nset xlabel 'x [mm]'\nset ylabel 'y [mm]'\nset zlabel 'z [mm]' rotate\nset view 60, 35\n"
         "set ticslevel 0\nsplot '" +
         file + "' u 2:3:4 w l lt 1 dt 2 title 'desired', '' u 5:6:7 w l lt 2 title 'actual'\n";
}

}  // namespace psplab
