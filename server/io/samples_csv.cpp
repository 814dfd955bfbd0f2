#include "server/io/samples_csv.hpp"

namespace psplab {

void write_samples_csv_header(std::ostream& out) {
  out.precision(kSamplesCsvPrecision);
  out << "step,time_s,tool_des_x_m,tool_des_y_m,tool_des_z_m,tool_x_m,tool_y_m,tool_z_m,tool_error_m";
  for (const char* col : {"theta_ref", "theta", "e", "tau", "u_fnn", "u_smc", "s", "rules", "saturated", "at_stop"})
    for (int j = 1; j <= 3; ++j) out << ',' << col << '_' << j;
  out << ",disturbances,loop_time_s,compute_time_s\n";
}

void write_samples_csv_row(std::ostream& out, const Sample& s) {
  out << s.step << ',' << s.time;
  for (const Vec3* v : {&s.tool_desired, &s.tool_actual}) out << ',' << v->x() << ',' << v->y() << ',' << v->z();
  out << ',' << s.tool_error;
  for (const Vec3* v : {&s.angle_desired, &s.angle_actual, &s.angle_error, &s.torque, &s.u_fnn, &s.u_smc, &s.surface})
    out << ',' << v->x() << ',' << v->y() << ',' << v->z();
  for (int r : s.rules) out << ',' << r;
  for (bool b : s.saturated) out << ',' << int(b);
  for (bool b : s.at_stop) out << ',' << int(b);
  out << ',' << s.disturbances << ',' << s.loop_time << ',' << s.compute_time << '\n';
}

}  // namespace psplab
