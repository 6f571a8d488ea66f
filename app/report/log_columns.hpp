#pragma once
// log.csv: one row per logged cycle, its columns one table of {names, getter} from which both the
// header and every row come. A group of columns has its names and one getter writing exactly that
// many cells (a pose's six, τ's one per joint); RunLog checks the count per group in debug builds
// and CsvLog the row's against the header's.
//
//   t, phase                                     s after the cycle's step; phase index
//   des_r_*, des_l_*, ref_r_*, ref_l_*, meas_r_*, meas_l_*   poses [x y z rx ry rz] (m, rotation
//                                                vector in rad), desired / reference / measured
//   err_ref_*, err_plant_*                       relative pose − the band's centre (reference, plant)
//   margin_ref_*, margin_plant_*                 min(d − d_low, d_high − d)
//   qp_status, outcome, qp_iterations, qp_active the IK's report (−1, −1, 0, −1 on a skipped cycle)
//   qp_solve_us, cycle_us                        wall clock (only with timing)
//   fault, reaction                              FaultBit flags, Reaction
//   tau_<joint>                                  the stabilizer's torque per QP joint
//   qd_<joint>                                   the plant's joint speed (only with joint_speeds)
//   qref_<joint>, q_<joint>                      the reference's and the plant's joint position (only
//                                                with joint_positions)
//   obj_*                                        the scene object's figures (only with an object)

#include <string>
#include <vector>

#include "csv_log.hpp"
#include "cycle_record.hpp"

namespace duet::app {

struct LogColumns {
  std::vector<std::string> names;
  void (*write)(const CycleRecord& r, CsvLog& log);  // writes names.size() cells
};

struct LogLayout {
  std::vector<std::string> qp_joints;  // tau_<joint> columns
  bool timing = true;                  // the wall-clock columns
  bool object = false;                 // the obj_* columns
  bool self_collision = false;         // the sc_* columns
  bool joint_speeds = false;           // the qd_<joint> columns
  bool joint_positions = false;        // the qref_<joint>, q_<joint> columns
};

// the table of log.csv's columns for `layout`
std::vector<LogColumns> log_columns(const LogLayout& layout);

class RunLog {
 public:
  // Opens `path` and writes the header. Throws RuntimeFailure when the file cannot be written.
  void open(const std::string& path, const LogLayout& layout);
  // One row; false when the write failed (disk full, ...). Allocates nothing.
  bool write(const CycleRecord& r);
  bool flush() { return csv_.flush(); }
  void close() { csv_.close(); }

 private:
  std::vector<LogColumns> table_;
  CsvLog csv_;
};

}  // namespace duet::app
