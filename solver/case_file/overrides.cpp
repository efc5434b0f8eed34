// --set overrides: path=value edits of the case's YAML tree before it is read.
#include <algorithm>
#include <cctype>

#include "solver/case_file/case_input.hpp"

namespace upanel::case_file {
namespace {

/// Splits "bodies.0.motion.velocity" (or "bodies[0].motion.velocity") into its keys and indices.
std::optional<std::vector<std::string>> split_override_path(const std::string& path) {
  std::string p;
  for (char c : path) {
    if (c == '[')
      p += '.';
    else if (c != ']')
      p += c;
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = p.find('.', start);
    const std::string part = p.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!is_valid_name(part)) return std::nullopt;
    parts.push_back(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

bool is_index(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

}  // namespace

void apply_overrides(Diagnostics& d, YAML::Node& root, const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) {
    const std::size_t eq = text.find('=');
    const std::optional<std::vector<std::string>> parts =
        eq == std::string::npos ? std::nullopt : split_override_path(trim(text.substr(0, eq)));
    if (!parts) {
      d.report_override(text,
                        "expected path=value, e.g. bodies.0.motion.velocity=[-10,0,0] (keys separated by '.', "
                        "list items by index)");
      continue;
    }
    YAML::Node value;
    try {
      value = YAML::Load(text.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      d.report_override(text, "the value is not valid YAML: " + e.msg);
      continue;
    }
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    YAML::Node cur = root;
    std::string field;
    bool ok = true;
    for (std::size_t i = 0; i < parts->size() && ok; ++i) {
      const std::string& part = (*parts)[i];
      const bool last = i + 1 == parts->size();
      const std::string shown = field.empty() ? "the case" : "'" + field + "'";
      if (cur.IsSequence()) {
        if (!is_index(part) || part.size() > 9 || std::stoul(part) >= cur.size()) {
          d.report_override(text, "unknown path: " + shown + " is a list of " + std::to_string(cur.size()) +
                                      " items; address them by index 0.." +
                                      std::to_string(cur.size() - (cur.size() > 0)) + " (got '" + part + "')");
          ok = false;
          break;
        }
        const std::size_t idx = std::stoul(part);
        field = join_index(field, idx);
        if (last) {
          cur[idx] = value;
        } else {
          YAML::Node next = cur[idx];
          cur.reset(next);
        }
      } else if (cur.IsMap() || cur.IsNull() || !cur.IsDefined()) {
        if (is_index(part)) {
          d.report_override(text, "unknown path: " + shown + " is not a list, so it has no item " + part +
                                      " (lists cannot be created by --set; set the whole list instead)");
          ok = false;
          break;
        }
        field = join_key(field, part);
        if (last) {
          cur[part] = value;
        } else {
          YAML::Node next = cur[part];
          cur.reset(next);
        }
      } else {
        d.report_override(
            text, "unknown path: " + shown + " is a value (" + describe(cur) + "), so it has no key '" + part + "'");
        ok = false;
      }
    }
    if (ok) d.add_override(AppliedOverride{text, field});
  }
}

}  // namespace upanel::case_file
