#include "faceover/anim/face_model.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <regex>
#include <sstream>

#include "faceover/support/error.h"

namespace faceover::anim {

using mpeg4::FdpId;

mpeg4::FdpPositions FaceModel::neutral_fdps() const {
  mpeg4::FdpPositions out;
  for (int f = 0; f < mpeg4::kFdpCount; ++f) {
    const auto& vs = fdp_vertices[static_cast<size_t>(f)];
    if (vs.empty()) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v : vs) sum += vertices.at(static_cast<size_t>(v));
    out.set(FdpId::from_dense_index(f), sum / static_cast<double>(vs.size()));
  }
  return out;
}

mpeg4::Fapu FaceModel::fapu() const { return mpeg4::fapu_from_neutral(neutral_fdps()); }

std::array<Eigen::Vector3d, mpeg4::kFdpCount> FaceModel::fdp_displacements(int au) const {
  const auto it = actions.find(au);
  if (it == actions.end()) throw Error("face model '" + name + "' has no AU" + std::to_string(au));
  std::map<int, Eigen::Vector3d> per_vertex;
  for (const VertexDisplacement& d : it->second) {
    auto [pos, inserted] = per_vertex.try_emplace(d.vertex, Eigen::Vector3d::Zero());
    pos->second += d.delta;
  }
  std::array<Eigen::Vector3d, mpeg4::kFdpCount> out;
  for (int f = 0; f < mpeg4::kFdpCount; ++f) {
    const auto& vs = fdp_vertices[static_cast<size_t>(f)];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int v : vs)
      if (auto p = per_vertex.find(v); p != per_vertex.end()) sum += p->second;
    out[static_cast<size_t>(f)] = vs.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sum / static_cast<double>(vs.size()));
  }
  return out;
}

void FaceModel::validate() const {
  const auto n = static_cast<int>(vertices.size());
  auto check = [&](int v, const std::string& where) {
    if (v < 0 || v >= n)
      throw Error("face model '" + name + "': " + where + " refers to vertex " + std::to_string(v) + " of " + std::to_string(n));
  };
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int v : triangles[t]) check(v, "triangle " + std::to_string(t));
  for (int f = 0; f < mpeg4::kFdpCount; ++f)
    for (int v : fdp_vertices[static_cast<size_t>(f)]) check(v, "FDP " + FdpId::from_dense_index(f).to_string());
  for (const auto& [au, moves] : actions)
    for (const auto& d : moves) check(d.vertex, "AU" + std::to_string(au));
  for (int au : kModelAus)
    if (!actions.contains(au)) throw Error("face model '" + name + "' lacks AU" + std::to_string(au));
  if (!fapu().valid()) throw Error("face model '" + name + "': FAPU not measurable on the neutral shape");
}

// ---- .wfm reader -------------------------------------------------------------------

namespace {

struct Line {
  int number;
  std::vector<std::string> tokens;
  std::vector<std::string> comments;  // comment lines since the previous data line
};

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

class Reader {
 public:
  Reader(const std::string& text, std::string source) : source_(std::move(source)) {
    std::istringstream in(text);
    std::string raw;
    int n = 0;
    std::vector<std::string> comments;
    while (std::getline(in, raw)) {
      ++n;
      const std::string t = trim(raw);
      if (t.empty()) continue;
      if (t[0] == '#') {
        comments.push_back(trim(t.substr(1)));
        continue;
      }
      Line l{n, {}, std::move(comments)};
      comments.clear();
      std::istringstream ts(t);
      std::string tok;
      while (ts >> tok) l.tokens.push_back(tok);
      lines_.push_back(std::move(l));
    }
    last_line_ = n;
  }

  bool at_end() const { return pos_ >= lines_.size(); }

  const Line& next(const std::string& expecting) {
    if (at_end())
      throw Error(source_ + ":" + std::to_string(last_line_) + ": file ends; expected " + expecting);
    return lines_[pos_++];
  }

  [[noreturn]] void fail(const Line& l, const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(l.number) + ": " + what);
  }

  int count(const std::string& what) {
    const Line& l = next(what);
    if (l.tokens.size() != 1) fail(l, "expected " + what + " (one integer), got " + std::to_string(l.tokens.size()) + " tokens");
    const int v = to_int(l, l.tokens[0], what);
    if (v < 0) fail(l, what + " must be >= 0");
    return v;
  }

  int to_int(const Line& l, const std::string& s, const std::string& what) const {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      fail(l, what + ": '" + s + "' is not an integer");
    }
    if (used != s.size()) fail(l, what + ": '" + s + "' is not an integer");
    return v;
  }

  double to_double(const Line& l, const std::string& s, const std::string& what) const {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      fail(l, what + ": '" + s + "' is not a number");
    }
    if (used != s.size()) fail(l, what + ": '" + s + "' is not a number");
    return v;
  }

  std::vector<WfmFile::Unit> units(const std::string& kind, int n_vertices) {
    const int n = count("number of " + kind);
    std::vector<WfmFile::Unit> out;
    for (int u = 0; u < n; ++u) {
      const std::string what = kind + " " + std::to_string(u);
      const Line& head = next("vertex count of " + what);
      WfmFile::Unit unit;
      if (!head.comments.empty()) unit.name = head.comments.front();
      for (size_t c = 1; c < head.comments.size(); ++c) {
        const std::string& s = head.comments[c];
        if (s == "MNS" || s == "MW" || s == "ENS" || s == "ES" || s == "IRISD") unit.fapu = s;
      }
      if (head.tokens.size() != 1) fail(head, "expected the vertex count of " + what + " (one integer)");
      const int k = to_int(head, head.tokens[0], "vertex count of " + what);
      if (k < 0) fail(head, "vertex count of " + what + " must be >= 0");
      for (int i = 0; i < k; ++i) {
        const Line& l = next("'vertex dx dy dz' of " + what);
        if (l.tokens.size() != 4) fail(l, "expected 'vertex dx dy dz' in " + what + ", got " + std::to_string(l.tokens.size()) + " tokens");
        VertexDisplacement d;
        d.vertex = to_int(l, l.tokens[0], "vertex of " + what);
        if (d.vertex < 0 || d.vertex >= n_vertices)
          fail(l, what + " moves vertex " + std::to_string(d.vertex) + ", but the model has " + std::to_string(n_vertices));
        d.delta = {to_double(l, l.tokens[1], "dx"), to_double(l, l.tokens[2], "dy"), to_double(l, l.tokens[3], "dz")};
        unit.moves.push_back(d);
      }
      out.push_back(std::move(unit));
    }
    return out;
  }

 private:
  std::string source_;
  std::vector<Line> lines_;
  size_t pos_ = 0;
  int last_line_ = 0;
};

}  // namespace

WfmFile parse_wfm(const std::string& text, const std::string& source_name) {
  Reader r(text, source_name);
  WfmFile w;
  const int nv = r.count("number of vertices");
  if (nv == 0) throw Error(source_name + ": the vertex list is empty");
  for (int i = 0; i < nv; ++i) {
    const Line& l = r.next("vertex " + std::to_string(i) + " 'x y z'");
    if (l.tokens.size() != 3) r.fail(l, "expected 'x y z' for vertex " + std::to_string(i) + ", got " + std::to_string(l.tokens.size()) + " tokens");
    w.vertices.emplace_back(r.to_double(l, l.tokens[0], "x"), r.to_double(l, l.tokens[1], "y"), r.to_double(l, l.tokens[2], "z"));
  }
  const int nf = r.count("number of faces");
  for (int i = 0; i < nf; ++i) {
    const Line& l = r.next("face " + std::to_string(i) + " 'v0 v1 v2'");
    if (l.tokens.size() != 3) r.fail(l, "expected 'v0 v1 v2' for face " + std::to_string(i));
    std::array<int, 3> f{};
    for (int k = 0; k < 3; ++k) {
      f[static_cast<size_t>(k)] = r.to_int(l, l.tokens[static_cast<size_t>(k)], "face vertex");
      if (f[static_cast<size_t>(k)] < 0 || f[static_cast<size_t>(k)] >= nv)
        r.fail(l, "face " + std::to_string(i) + " uses vertex " + std::to_string(f[static_cast<size_t>(k)]) + " of " + std::to_string(nv));
    }
    w.faces.push_back(f);
  }
  w.animation_units = r.units("animation unit", nv);
  if (!r.at_end()) w.shape_units = r.units("shape unit", nv);
  // Animation/shape parameters, texture and global motion follow; faceover does not use them.
  return w;
}

WfmFile read_wfm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open face model " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_wfm(ss.str(), path.string());
}

const std::array<std::vector<int>, mpeg4::kFdpCount>& candide3_fdp_vertices() {
  static const std::array<std::vector<int>, mpeg4::kFdpCount> map = [] {
    std::array<std::vector<int>, mpeg4::kFdpCount> m;
    const std::pair<const char*, std::vector<int>> rows[] = {
        {"2.1", {10}}, {"2.2", {87}}, {"2.3", {40}}, {"2.4", {88}}, {"2.5", {89}}, {"2.6", {81}}, {"2.7", {82}},
        {"2.8", {83}}, {"2.9", {84}}, {"2.10", {9}}, {"2.11", {32}}, {"2.12", {65}}, {"2.13", {30}}, {"2.14", {63}},
        {"3.1", {21}}, {"3.2", {54}}, {"3.3", {22}}, {"3.4", {55}}, {"3.5", {67, 68, 71, 72}}, {"3.6", {69, 70, 73, 74}},
        {"3.7", {20}}, {"3.8", {56}}, {"3.9", {24}}, {"3.10", {57}}, {"3.11", {23}}, {"3.12", {53}}, {"3.13", {19}},
        {"3.14", {52}}, {"4.1", {17}}, {"4.2", {50}}, {"4.3", {16}}, {"4.4", {49}}, {"4.5", {15}}, {"4.6", {48}},
        {"5.1", {90}}, {"5.2", {91}}, {"5.3", {27}}, {"5.4", {60}}, {"8.1", {7}}, {"8.2", {8}}, {"8.3", {31}},
        {"8.4", {64}}, {"8.5", {79}}, {"8.6", {80}}, {"8.7", {85}}, {"8.8", {86}}, {"8.9", {66}}, {"8.10", {33}},
        {"9.1", {26}}, {"9.2", {59}}, {"9.3", {5}}, {"9.4", {112}}, {"9.5", {111}}, {"9.6", {78}}, {"9.7", {77}},
        {"9.12", {94}}, {"9.13", {92}}, {"9.14", {93}}, {"9.15", {6}}, {"10.7", {28}}, {"10.8", {61}},
        {"10.9", {29}}, {"10.10", {62}}, {"11.1", {1, 34}}, {"11.2", {46}}, {"11.3", {13}}, {"11.4", {0}},
    };
    for (const auto& [id, vs] : rows) m[static_cast<size_t>(FdpId::parse(id).dense_index())] = vs;
    return m;
  }();
  return map;
}

namespace {

// Synthesis recipes: FACS AU → (FAP number, value in that FAP's units). faceover's own
// choices (docs/animation.md), used for any AU a loaded .wfm does not implement.
const std::map<int, std::vector<std::pair<int, double>>> kRecipes = {
    {1, {{31, 150}, {32, 150}, {33, 60}, {34, 60}}},
    {2, {{35, 150}, {36, 150}, {33, 100}, {34, 100}, {31, 30}, {32, 30}}},
    {4, {{31, -120}, {32, -120}, {33, -90}, {34, -90}, {35, -40}, {36, -40}, {37, 60}, {38, 60}}},
    {6, {{41, 100}, {42, 100}, {21, 150}, {22, 150}}},
    {9, {{61, 60}, {62, 60}, {63, 30}, {51, -60}, {4, -50}}},
    {12, {{59, 150}, {60, 150}, {12, 150}, {13, 150}, {53, 120}, {54, 120}, {6, 120}, {7, 120}, {41, 60}, {42, 60}}},
    {16, {{16, 250}, {17, 250}, {53, -150}, {54, -150}, {6, -130}, {7, -130}}},
    {20, {{53, 150}, {54, 150}, {6, 150}, {7, 150}}},
    {26, {{3, 600}}},
    {45, {{19, 900}, {20, 900}, {21, 100}, {22, 100}}},
};

std::vector<int> facs_numbers(const std::string& name) {
  // "AUV11 Jaw drop (AU26/27)" → {26, 27}; "Eyes closed (AU42/43/44/45)" → {42..45}.
  std::vector<int> out;
  const auto open = name.find("(AU");
  if (open == std::string::npos) return out;
  const auto close = name.find(')', open);
  const std::string inner = name.substr(open + 3, close == std::string::npos ? std::string::npos : close - open - 3);
  std::string digits;
  for (char c : inner + "/") {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      digits += c;
    } else if (!digits.empty()) {
      out.push_back(std::stoi(digits));
      digits.clear();
    }
  }
  return out;
}

std::optional<int> fap_number(const std::string& name) {
  static const std::regex re(R"(^FAP\s*(\d+)\b)");
  std::smatch m;
  if (std::regex_search(name, m, re)) return std::stoi(m[1].str());
  return std::nullopt;
}

mpeg4::FapUnit unit_from_label(const std::string& label, mpeg4::FapUnit fallback) {
  if (label == "MNS") return mpeg4::FapUnit::MNS;
  if (label == "MW") return mpeg4::FapUnit::MW;
  if (label == "ENS") return mpeg4::FapUnit::ENS;
  if (label == "ES") return mpeg4::FapUnit::ES;
  if (label == "IRISD") return mpeg4::FapUnit::IRISD;
  return fallback;
}

}  // namespace

FaceModel face_model_from_wfm(const WfmFile& wfm, const std::string& name,
                              const std::optional<std::array<std::vector<int>, mpeg4::kFdpCount>>& fdp_vertices) {
  FaceModel m;
  m.name = name;
  m.vertices = wfm.vertices;
  m.triangles = wfm.faces;
  if (fdp_vertices) {
    m.fdp_vertices = *fdp_vertices;
  } else {
    if (wfm.vertices.size() < 113)
      throw Error(name + ": " + std::to_string(wfm.vertices.size()) +
                  " vertices; the CANDIDE-3 FDP map needs the 113-vertex CANDIDE-3 topology (or pass an FDP map)");
    m.fdp_vertices = candide3_fdp_vertices();
  }
  const mpeg4::Fapu fapu = m.fapu();  // throws naming the missing FDP

  std::map<int, const WfmFile::Unit*> fap_units;
  for (const WfmFile::Unit& u : wfm.animation_units) {
    if (auto n = fap_number(u.name)) {
      fap_units[*n] = &u;
      continue;
    }
    for (int au : facs_numbers(u.name))
      if (!m.actions.contains(au)) m.actions[au] = u.moves;
  }
  for (int au : kModelAus) {
    if (m.actions.contains(au)) continue;
    std::vector<VertexDisplacement> moves;
    for (const auto& [fap_n, value] : kRecipes.at(au)) {
      const auto it = fap_units.find(fap_n);
      if (it == fap_units.end()) continue;
      const mpeg4::FapUnit unit = unit_from_label(it->second->fapu, mpeg4::fap(fap_n).unit);
      const double scale = value * fapu.unit(unit);
      for (const VertexDisplacement& d : it->second->moves) moves.push_back({d.vertex, scale * d.delta});
    }
    if (moves.empty())
      throw Error(name + ": AU" + std::to_string(au) +
                  " is neither in the file (an animation unit named '(AU" + std::to_string(au) +
                  ")') nor can be synthesised (none of its FAP units is present)");
    m.actions[au] = std::move(moves);
  }
  m.validate();
  return m;
}

}  // namespace faceover::anim
