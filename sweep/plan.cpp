// The sweep's members and sweep.json.
#include "sweep/plan.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "common/errors.hpp"
#include "common/file_io.hpp"
#include "common/text.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A value as part of a file name: letters, digits and ".+-" kept, runs of anything else
/// ("[0, 0, 1.5]") one '_'.
std::string file_safe(const std::string& value) {
  std::string out;
  for (const char c : value) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-')
      out += c;
    else if (!out.empty() && out.back() != '_')
      out += '_';
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

}  // namespace

std::string Plan::run_dir(const Member& m) const { return (fs::path(directory) / m.name).string(); }
std::string Plan::case_path(const Member& m) const { return (fs::path(directory) / (m.name + ".yaml")).string(); }
std::string Plan::log_path(const Member& m) const { return (fs::path(directory) / (m.name + ".log")).string(); }

std::vector<std::string> Plan::overrides(const Member& m) const {
  std::vector<std::string> out = fixed;
  for (std::size_t a = 0; a < keys.size(); ++a) out.push_back(keys[a] + "=" + m.values[a]);
  return out;
}

std::vector<Member> make_members(const std::vector<case_file::SweepAxis>& axes, case_file::SweepCombine combine) {
  std::vector<Member> members;
  if (axes.empty()) return members;
  // The grid's dimensions: groups of zipped axes (all axes one group when combine is zip).
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string& g = combine == case_file::SweepCombine::Zip ? std::string("zip") : axes[a].group;
    auto same = std::find_if(groups.begin(), groups.end(), [&](const std::vector<std::size_t>& grp) {
      const std::string& h = combine == case_file::SweepCombine::Zip ? std::string("zip") : axes[grp.front()].group;
      return !g.empty() && g == h;
    });
    if (same == groups.end())
      groups.push_back({a});
    else
      same->push_back(a);
  }
  double count = 1.0;
  for (const std::vector<std::size_t>& grp : groups) {
    const case_file::SweepAxis& lead = axes[grp.front()];
    for (std::size_t a : grp)
      if (axes[a].values.size() != lead.values.size())
        throw InputError(InputProblem{"--set", 0, 0, axes[a].path,
                                      "zipped keys take the k-th value of each, so they must list equally many: " +
                                          std::to_string(axes[a].values.size()) + " here, " +
                                          std::to_string(lead.values.size()) + " for " + lead.path});
    count *= static_cast<double>(lead.values.size());
  }
  if (count > static_cast<double>(case_file::kMaxSweepMembers))
    throw InputError(InputProblem{"--set", 0, 0, axes.front().path,
                                  "the grid of the swept keys has " + std::to_string(static_cast<long long>(count)) +
                                      " members; at most " + std::to_string(case_file::kMaxSweepMembers) +
                                      " in one sweep"});
  std::vector<std::string> labels;
  for (const case_file::SweepAxis& a : axes) labels.push_back(short_key(a.path));
  for (std::size_t a = 0; a < labels.size(); ++a)
    if (std::count(labels.begin(), labels.end(), labels[a]) > 1) labels[a] = axes[a].path;
  std::vector<std::size_t> at(groups.size(), 0);
  std::set<std::string> taken;
  for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
    Member m;
    m.index = static_cast<int>(k);
    m.values.resize(axes.size());
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const case_file::SweepAxis& lead = axes[groups[g].front()];
      for (std::size_t a : groups[g]) m.values[a] = axes[a].values[at[g]];
      if (!lead.labels.empty() && !lead.group.empty()) {
        m.name += (m.name.empty() ? "" : ",") + lead.group + "=" + file_safe(lead.labels[at[g]]);
      } else {
        for (std::size_t a : groups[g])
          m.name += (m.name.empty() ? "" : ",") + labels[a] + "=" + file_safe(axes[a].values[at[g]]);
      }
    }
    // Names that cannot be one file name, or would repeat ("[1,2]" and "[1, 2]"), fall back.
    if (m.name.size() > 200 || m.name.front() == '.' || taken.count(m.name)) m.name = "member_" + std::to_string(k);
    taken.insert(m.name);
    members.push_back(std::move(m));
    for (std::size_t g = groups.size(); g-- > 0;) {
      if (++at[g] < axes[groups[g].front()].values.size()) break;
      at[g] = 0;
    }
  }
  return members;
}

void write_plan(const Plan& plan) {
  json j;
  j["format"] = "upanel sweep plan";
  j["version"] = 1;
  j["source"] = plan.source;
  j["case_file"] = plan.case_file;
  j["case_name"] = plan.case_name;
  j["combine"] = plan.combine == case_file::SweepCombine::Zip ? "zip" : "grid";
  j["keys"] = plan.keys;
  j["fixed"] = plan.fixed;
  j["engine"] = plan.engine;
  j["jobs"] = plan.jobs;
  j["slurm"] = {{"partition", plan.slurm.partition},
                {"time", plan.slurm.time},
                {"cpus_per_task", plan.slurm.cpus_per_task},
                {"memory", plan.slurm.memory},
                {"options", plan.slurm.options}};
  json members = json::array();
  for (const Member& m : plan.members)
    members.push_back({{"index", m.index}, {"name", m.name}, {"values", m.values}, {"steps", m.steps}});
  j["members"] = members;
  snapshot::write_file_atomic((fs::path(plan.directory) / kPlanFile).string(), j.dump(2) + "\n");
}

Plan read_plan(const std::string& directory) {
  const std::string path = (fs::path(directory) / kPlanFile).string();
  if (const std::string why = input_file_problem(path); !why.empty())
    throw IoError("cannot read the sweep plan " + path + ": " + why + " (is " + directory +
                  " a sweep directory that `upanel sweep` wrote?)");
  Plan p;
  try {
    const json j = json::parse(read_file(path));
    if (j.value("format", "") != "upanel sweep plan") throw IoError(path + ": not an upanel sweep plan");
    if (j.at("version").get<int>() > 1)
      throw IoError(path + ": written by a newer upanel (plan version " + std::to_string(j.at("version").get<int>()) +
                    "); use that version");
    std::error_code ec;
    p.directory = fs::absolute(directory, ec).lexically_normal().string();
    if (!p.directory.empty() && p.directory.back() == '/') p.directory.pop_back();
    p.source = j.at("source").get<std::string>();
    p.case_file = j.at("case_file").get<std::string>();
    p.case_name = j.at("case_name").get<std::string>();
    p.combine =
        j.at("combine").get<std::string>() == "zip" ? case_file::SweepCombine::Zip : case_file::SweepCombine::Grid;
    p.keys = j.at("keys").get<std::vector<std::string>>();
    p.fixed = j.at("fixed").get<std::vector<std::string>>();
    p.engine = j.at("engine").get<std::string>();
    p.jobs = j.at("jobs").get<int>();
    const json& s = j.at("slurm");
    p.slurm.partition = s.at("partition").get<std::string>();
    p.slurm.time = s.at("time").get<std::string>();
    p.slurm.cpus_per_task = s.at("cpus_per_task").get<int>();
    p.slurm.memory = s.at("memory").get<std::string>();
    p.slurm.options = s.at("options").get<std::vector<std::string>>();
    for (const json& m : j.at("members")) {
      Member member{m.at("index").get<int>(), m.at("name").get<std::string>(),
                    m.at("values").get<std::vector<std::string>>(), m.at("steps").get<int>()};
      if (member.values.size() != p.keys.size() || member.name.empty() || member.name.find('/') != std::string::npos ||
          member.name.front() == '.')
        throw IoError(path + ": member " + std::to_string(member.index) + " is malformed");
      p.members.push_back(std::move(member));
    }
  } catch (const json::exception& e) {
    throw IoError(path + ": " + e.what());
  }
  return p;
}

}  // namespace upanel::sweep
