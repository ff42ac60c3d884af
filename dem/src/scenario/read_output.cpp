// output: {every, vtk, csv, checkpoint_every, progress_every}; domain: {min, max}.
#include "scenario_sections.hpp"

namespace pb::dem {

void read_output(const ConfigNode& root, Scenario& s) {
  const ConfigNode o = root.sub("output");
  o.allow({"every", "vtk", "csv", "checkpoint_every", "progress_every"});
  s.output.every = o.number("every", 0.0);
  s.output.vtk = o.boolean("vtk", s.output.vtk);
  s.output.csv = o.boolean("csv", s.output.csv);
  s.output.checkpoint_every = o.number("checkpoint_every", 0.0);
  s.output.progress_every = o.number("progress_every", 2.0);
  if (s.output.every < 0 || s.output.checkpoint_every < 0) o.fail("intervals must be >= 0");
  if (root.has("domain")) {
    const ConfigNode d = root.need("domain");
    d.allow({"min", "max"});
    const Eigen::Vector3d lo = d.vec3("min"), hi = d.vec3("max");
    if (!(hi.array() > lo.array()).all()) d.fail("max must exceed min on every axis");
    s.domain = Eigen::AlignedBox3d(lo, hi);
  }
}

}  // namespace pb::dem
