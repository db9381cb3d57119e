#include "faceover/tracker_reference/measures.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"

namespace faceover::tracker_reference {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / M_PI;

cv::Point2d mean_of(const Landmarks& l, int first, int count) {
  cv::Point2d s(0, 0);
  for (int i = first; i < first + count; ++i) s += l[size_t(i)];
  return s * (1.0 / count);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

[[noreturn]] void fail(const std::filesystem::path& p, int line, const std::string& what) {
  throw faceover::Error(p.string() + ":" + std::to_string(line) + ": " + what);
}

double to_double(const std::string& s, const std::filesystem::path& p, int line, const std::string& column) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    fail(p, line, "column '" + column + "' is not a number: '" + s + "'");
  }
}

}  // namespace

const std::array<GenericFacePoint, 6>& generic_face() {
  // The OpenCV head-pose examples' model (x right, y up, z towards the camera), here with
  // y and z negated: x right, y down, z away from the camera.
  static const std::array<GenericFacePoint, 6> face{{
      {30, {0.0, 0.0, 0.0}},          // nose tip
      {8, {0.0, 330.0, 65.0}},        // chin
      {36, {-225.0, -170.0, 135.0}},  // outer corner of the eye on the image's left
      {45, {225.0, -170.0, 135.0}},   // outer corner of the eye on the image's right
      {48, {-150.0, 150.0, 125.0}},   // mouth corner, image left
      {54, {150.0, 150.0, 125.0}},    // mouth corner, image right
  }};
  return face;
}

Angles rotation_to_angles(const cv::Matx33d& r) {
  const cv::Vec3d n = r * cv::Vec3d(0, 0, -1);  // where the face looks
  const cv::Vec3d e = r * cv::Vec3d(1, 0, 0);   // its eye axis, towards the subject's left
  Angles a;
  a.yaw_rad = std::atan2(n[0], -n[2]);
  a.pitch_rad = std::atan2(n[1], std::hypot(n[0], n[2]));
  a.roll_rad = std::atan2(-e[1], e[0]);
  return a;
}

cv::Matx33d assumed_camera(cv::Size s) {
  const double f = s.width;
  return {f, 0, (s.width - 1) / 2.0, 0, f, (s.height - 1) / 2.0, 0, 0, 1};
}

ReferenceFrame measure(const Landmarks& l, cv::Size frame_size) {
  ReferenceFrame out;
  out.right_eye_px = mean_of(l, 36, 6);
  out.left_eye_px = mean_of(l, 42, 6);
  out.eye_separation_px = cv::norm(out.left_eye_px - out.right_eye_px);
  if (!(out.eye_separation_px > 1.0) || frame_size.width <= 0 || frame_size.height <= 0) return out;
  const double dx = out.left_eye_px.x - out.right_eye_px.x;
  out.roll_rad = dx != 0 ? std::atan((out.right_eye_px.y - out.left_eye_px.y) / dx) : 0.0;
  const double gap = (cv::norm(l[61] - l[67]) + cv::norm(l[62] - l[66]) + cv::norm(l[63] - l[65])) / 3.0;
  out.lip_gap = gap / out.eye_separation_px;
  out.lips_apart = out.lip_gap > kLipsApartGap;
  // The eye line's frame: `along` towards the subject's left eye, `up` perpendicular.
  const cv::Point2d along = (out.left_eye_px - out.right_eye_px) * (1.0 / out.eye_separation_px);
  const cv::Point2d up(along.y, -along.x);
  const cv::Point2d eye_mid = 0.5 * (out.left_eye_px + out.right_eye_px);
  double brow = 0;
  for (int i = 17; i <= 26; ++i) brow += (l[size_t(i)] - eye_mid).dot(up);
  out.brow_height = brow / 10.0 / out.eye_separation_px;
  out.mouth_width = cv::norm(l[54] - l[48]) / out.eye_separation_px;
  out.nose_offset = (l[30] - eye_mid).dot(along) / out.eye_separation_px;
  out.eye_opening = (cv::norm(l[37] - l[41]) + cv::norm(l[38] - l[40]) + cv::norm(l[43] - l[47]) +
                     cv::norm(l[44] - l[46])) / 4.0 / out.eye_separation_px;
  out.valid = true;

  std::vector<cv::Point3d> model;
  std::vector<cv::Point2d> image;
  for (const auto& g : generic_face()) {
    model.push_back(g.position);
    image.push_back(l[size_t(g.landmark)]);
  }
  cv::Vec3d rvec, tvec;
  try {
    out.pose_valid = cv::solvePnP(model, image, assumed_camera(frame_size), cv::noArray(), rvec, tvec, false,
                                  cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception&) {
    out.pose_valid = false;
  }
  if (out.pose_valid && tvec[2] > 0) {
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    const Angles a = rotation_to_angles(r);
    out.yaw_rad = a.yaw_rad;
    out.pitch_rad = a.pitch_rad;
    // The same face without the chin (ReferenceFrame::pitch_no_chin_rad). Five points are
    // too few for solvePnP's DLT start, so it iterates from the six-point pose.
    std::vector<cv::Point3d> model5;
    std::vector<cv::Point2d> image5;
    for (std::size_t i = 0; i < model.size(); ++i) {
      if (generic_face()[i].landmark == 8) continue;
      model5.push_back(model[i]);
      image5.push_back(image[i]);
    }
    cv::Vec3d rvec5 = rvec, tvec5 = tvec;
    try {
      out.pose_no_chin_valid = cv::solvePnP(model5, image5, assumed_camera(frame_size), cv::noArray(), rvec5, tvec5,
                                            true, cv::SOLVEPNP_ITERATIVE) &&
                               tvec5[2] > 0;
    } catch (const cv::Exception&) {
      out.pose_no_chin_valid = false;
    }
    if (out.pose_no_chin_valid) {
      cv::Matx33d r5;
      cv::Rodrigues(rvec5, r5);
      out.pitch_no_chin_rad = rotation_to_angles(r5).pitch_rad;
    }
  } else {
    out.pose_valid = false;
  }
  return out;
}

AuProxies au_proxies(const ReferenceFrame& f, const ReferenceFrame& n, const AuProxyRule& r) {
  AuProxies a;
  if (!f.valid) return a;
  a.au2 = f.brow_height >= n.brow_height + r.brow_raise;
  a.au4 = f.brow_height <= n.brow_height - r.brow_lower;
  a.au12 = f.mouth_width >= n.mouth_width + r.corner_pull;
  a.au6 = a.au12 && f.eye_opening <= n.eye_opening - r.eye_narrow;
  return a;
}

// ---------------------------------------------------------------------------------------

std::vector<TrackerRow> read_tracker_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw faceover::Error("cannot open tracker CSV " + path.string());
  std::string line;
  if (!std::getline(in, line)) fail(path, 1, "empty file, expected faceover-track's header");
  const auto header = split_csv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  const char* needed[] = {"frame",  "found",    "left_eye_x", "left_eye_y",   "right_eye_x", "right_eye_y",
                          "yaw_deg", "pitch_deg", "roll_deg",   "mouth_height", "au26", "au2", "au4", "au6", "au12"};
  for (const char* n : needed)
    if (!col.count(n)) fail(path, 1, std::string("missing column '") + n + "'");
  std::vector<TrackerRow> rows;
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    const auto c = split_csv(line);
    if (c.size() < header.size()) fail(path, ln, "has " + std::to_string(c.size()) + " columns, header has " +
                                                     std::to_string(header.size()));
    auto num = [&](const char* n) { return to_double(c[col[n]], path, ln, n); };
    TrackerRow r;
    r.frame = int(num("frame"));
    r.found = num("found") != 0;
    if (r.found) {
      r.left_eye_px = {num("left_eye_x"), num("left_eye_y")};
      r.right_eye_px = {num("right_eye_x"), num("right_eye_y")};
      r.yaw_deg = num("yaw_deg");
      r.pitch_deg = num("pitch_deg");
      r.roll_deg = num("roll_deg");
      r.mouth_height = num("mouth_height");
      r.au26 = int(num("au26"));
      r.au2 = int(num("au2"));
      r.au4 = int(num("au4"));
      r.au6 = int(num("au6"));
      r.au12 = int(num("au12"));
    }
    rows.push_back(r);
  }
  return rows;
}

std::vector<ReferenceRow> read_reference_csv(const std::filesystem::path& path, cv::Size* frame_size) {
  std::ifstream in(path);
  if (!in) throw faceover::Error("cannot open reference CSV " + path.string());
  std::string line;
  int w = 0, h = 0;
  if (!std::getline(in, line) || std::sscanf(line.c_str(), "# face_reference frame_size %dx%d", &w, &h) != 2)
    fail(path, 1, "expected '# face_reference frame_size <w>x<h>'");
  if (frame_size) *frame_size = {w, h};
  if (!std::getline(in, line) || line.rfind("frame,face,detected,", 0) != 0)
    fail(path, 2, "expected the header 'frame,face,detected,x0,y0,...'");
  std::vector<ReferenceRow> rows;
  int ln = 2;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    const auto c = split_csv(line);
    if (c.size() != 3 + 2 * kLandmarkCount)
      fail(path, ln, "has " + std::to_string(c.size()) + " columns, expected " + std::to_string(3 + 2 * kLandmarkCount));
    ReferenceRow r;
    r.frame = int(to_double(c[0], path, ln, "frame"));
    r.face = int(to_double(c[1], path, ln, "face"));
    r.detected = to_double(c[2], path, ln, "detected") != 0;
    for (int i = 0; i < kLandmarkCount; ++i)
      r.landmarks[size_t(i)] = {to_double(c[size_t(3 + 2 * i)], path, ln, "x" + std::to_string(i)),
                                to_double(c[size_t(4 + 2 * i)], path, ln, "y" + std::to_string(i))};
    rows.push_back(r);
  }
  return rows;
}

void write_reference_csv(const std::filesystem::path& path, cv::Size s, const std::vector<ReferenceRow>& rows) {
  std::string out = "# face_reference frame_size " + std::to_string(s.width) + "x" + std::to_string(s.height) + "\n";
  out += "frame,face,detected";
  for (int i = 0; i < kLandmarkCount; ++i) out += ",x" + std::to_string(i) + ",y" + std::to_string(i);
  out += "\n";
  char buf[64];
  for (const auto& r : rows) {
    out += std::to_string(r.frame) + "," + std::to_string(r.face) + (r.detected ? ",1" : ",0");
    for (const auto& p : r.landmarks) {
      std::snprintf(buf, sizeof buf, ",%.1f,%.1f", p.x, p.y);
      out += buf;
    }
    out += "\n";
  }
  faceover::write_file_atomic(path, out);
}

void write_frame_scores_csv(const std::filesystem::path& path, const std::vector<FrameScore>& frames) {
  std::string out =
      "frame,actor_seen,found,on_face,midpoint_error_es,left_error_es,right_error_es,left_along_es,left_across_es,"
      "right_along_es,right_across_es,roll_deg,reference_roll_deg,yaw_deg,reference_yaw_deg,pitch_deg,"
      "reference_pitch_deg,reference_pose_valid,mouth_height,reference_lip_gap,au26,lips_apart\n";
  char buf[512];
  for (const auto& f : frames) {
    std::snprintf(buf, sizeof buf,
                  "%d,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%.4f,%.4f,%d,%d\n",
                  f.frame, int(f.actor_seen), int(f.found), int(f.on_face), f.midpoint_error_es, f.left_error_es,
                  f.right_error_es, f.left_along_es, f.left_across_es, f.right_along_es, f.right_across_es, f.roll_deg,
                  f.reference_roll_deg, f.yaw_deg, f.reference_yaw_deg, f.pitch_deg, f.reference_pitch_deg,
                  int(f.reference_pose_valid), f.mouth_height, f.reference_lip_gap, int(f.au26), int(f.lips_apart));
    out += buf;
  }
  faceover::write_file_atomic(path, out);
}

// ---------------------------------------------------------------------------------------

double median(std::vector<double> v) { return percentile(std::move(v), 50.0); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * double(v.size() - 1);
  const auto lo = std::size_t(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 3) return kNaN;
  const double n = double(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (!(saa > 0) || !(sbb > 0)) return kNaN;
  return sab / std::sqrt(saa * sbb);
}

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) return kNaN;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= double(x.size());
  my /= double(x.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0 ? sxy / sxx : kNaN;
}

double F1::f1() const {
  const int den = 2 * true_pos + false_pos + false_neg;
  return den > 0 ? 2.0 * true_pos / den : kNaN;
}

namespace {

/// Every valid reference face, measured once, by frame.
std::map<int, std::vector<ReferenceFrame>> valid_faces_by_frame(const std::vector<ReferenceRow>& reference,
                                                                cv::Size frame_size) {
  std::map<int, std::vector<ReferenceFrame>> by_frame;
  for (const auto& r : reference) {
    const ReferenceFrame m = measure(r.landmarks, frame_size);
    if (m.valid) by_frame[r.frame].push_back(m);
  }
  return by_frame;
}

std::map<int, ReferenceFrame> actor_of(const std::map<int, std::vector<ReferenceFrame>>& by_frame) {
  std::map<int, ReferenceFrame> actor;
  std::optional<std::pair<int, ReferenceFrame>> last;
  const auto mid = [](const ReferenceFrame& m) { return 0.5 * (m.left_eye_px + m.right_eye_px); };
  for (const auto& [frame, faces] : by_frame) {
    if (!last) {
      const auto largest = std::max_element(faces.begin(), faces.end(), [](const auto& a, const auto& b) {
        return a.eye_separation_px < b.eye_separation_px;
      });
      last = {frame, *largest};
      actor[frame] = *largest;
      continue;
    }
    const ReferenceFrame* nearest = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& m : faces) {
      const double d = cv::norm(mid(m) - mid(last->second)) / last->second.eye_separation_px;
      if (d < best) {
        best = d;
        nearest = &m;
      }
    }
    if (best <= kActorStepEsPerFrame * (frame - last->first)) {
      last = {frame, *nearest};
      actor[frame] = *nearest;
    }
  }
  return actor;
}

}  // namespace

std::map<int, ReferenceFrame> actor_faces(const std::vector<ReferenceRow>& reference, cv::Size frame_size) {
  return actor_of(valid_faces_by_frame(reference, frame_size));
}

ClipScore score_clip(const std::vector<TrackerRow>& tracker, const std::vector<ReferenceRow>& reference,
                     cv::Size frame_size, std::vector<FrameScore>* frames) {
  ClipScore s;
  s.frames = int(tracker.size());
  // Frames where the reference has a valid face, the actor's or not, each measured once.
  const std::map<int, std::vector<ReferenceFrame>> with_faces = valid_faces_by_frame(reference, frame_size);
  std::vector<double> eye_err, roll_err, roll_signed, roll_t, roll_r, yaw_t, yaw_r, pitch_t, pitch_r, mouth_t, mouth_r, all_yaw, all_pitch;
  std::vector<double> nose_cue;  // the reference's nose offset on the frames of yaw_r
  std::vector<double> pitch5_t, pitch5_r, all_pitch5;  // against the reference's pitch without the chin
  int within = 0;
  // The wrinkle AUs need the clip's median face first: keep each reference frame's face and
  // the tracker's states (all 0 where it was not on that face).
  std::vector<std::pair<ReferenceFrame, TrackerRow>> au_frames;
  const std::map<int, ReferenceFrame> actor = actor_of(with_faces);
  for (const auto& t : tracker) {
    if (!with_faces.count(t.frame)) continue;
    const auto it = actor.find(t.frame);
    FrameScore* fs = nullptr;
    if (frames) {
      frames->push_back({});
      fs = &frames->back();
      fs->frame = t.frame;
      fs->found = t.found;
    }
    if (it == actor.end()) {
      ++s.frames_without_actor;
      continue;
    }
    const ReferenceFrame* ref = &it->second;
    const double best = t.found ? cv::norm(0.5 * (t.left_eye_px + t.right_eye_px) -
                                           0.5 * (ref->left_eye_px + ref->right_eye_px)) / ref->eye_separation_px
                                : 0.0;
    if (fs) {
      fs->actor_seen = true;
      fs->on_face = t.found && best <= kOnFaceEs;
      fs->midpoint_error_es = best;
      fs->roll_deg = t.roll_deg;
      fs->reference_roll_deg = ref->roll_rad * kDeg;
      fs->yaw_deg = t.yaw_deg;
      fs->pitch_deg = t.pitch_deg;
      fs->reference_pose_valid = ref->pose_valid;
      fs->reference_yaw_deg = ref->yaw_rad * kDeg;
      fs->reference_pitch_deg = ref->pitch_rad * kDeg;
      fs->mouth_height = t.mouth_height;
      fs->reference_lip_gap = ref->lip_gap;
      fs->au26 = t.au26 != 0;
      fs->lips_apart = ref->lips_apart;
      if (fs->on_face) {
        const double es = ref->eye_separation_px;
        const cv::Point2d along = (ref->left_eye_px - ref->right_eye_px) / es, across(-along.y, along.x);
        const cv::Point2d dl = (t.left_eye_px - ref->left_eye_px) / es, dr = (t.right_eye_px - ref->right_eye_px) / es;
        fs->left_error_es = cv::norm(dl);
        fs->right_error_es = cv::norm(dr);
        fs->left_along_es = dl.dot(along);
        fs->left_across_es = dl.dot(across);
        fs->right_along_es = dr.dot(along);
        fs->right_across_es = dr.dot(across);
      }
    }
    ++s.reference_frames;
    if (ref->pose_valid) {
      all_yaw.push_back(ref->yaw_rad * kDeg);
      all_pitch.push_back(ref->pitch_rad * kDeg);
    }
    if (ref->pose_no_chin_valid) all_pitch5.push_back(ref->pitch_no_chin_rad * kDeg);
    const bool on_face = t.found && best <= kOnFaceEs;
    au_frames.push_back({*ref, on_face ? t : TrackerRow{}});
    if (!on_face) {
      if (ref->lips_apart) ++s.au26.false_neg;
      else ++s.au26.true_neg;
      continue;
    }
    ++s.scored_frames;
    const double es = ref->eye_separation_px;
    const double el = cv::norm(t.left_eye_px - ref->left_eye_px) / es;
    const double er = cv::norm(t.right_eye_px - ref->right_eye_px) / es;
    eye_err.push_back(el);
    eye_err.push_back(er);
    within += std::max(el, er) <= 0.10;
    roll_err.push_back(std::abs(t.roll_deg - ref->roll_rad * kDeg));
    roll_signed.push_back(t.roll_deg - ref->roll_rad * kDeg);
    roll_t.push_back(t.roll_deg);
    roll_r.push_back(ref->roll_rad * kDeg);
    if (ref->pose_valid) {
      yaw_t.push_back(t.yaw_deg);
      yaw_r.push_back(ref->yaw_rad * kDeg);
      nose_cue.push_back(ref->nose_offset);
      pitch_t.push_back(t.pitch_deg);
      pitch_r.push_back(ref->pitch_rad * kDeg);
    }
    if (ref->pose_no_chin_valid) {
      pitch5_t.push_back(t.pitch_deg);
      pitch5_r.push_back(ref->pitch_no_chin_rad * kDeg);
    }
    mouth_t.push_back(t.mouth_height);
    mouth_r.push_back(ref->lip_gap);
    const bool open = t.au26 != 0;
    if (open && ref->lips_apart) ++s.au26.true_pos;
    else if (open) ++s.au26.false_pos;
    else if (ref->lips_apart) ++s.au26.false_neg;
    else ++s.au26.true_neg;
  }
  ReferenceFrame neutral;
  {
    std::vector<double> brow, width, opening;
    for (const auto& [r, t] : au_frames) {
      brow.push_back(r.brow_height);
      width.push_back(r.mouth_width);
      opening.push_back(r.eye_opening);
    }
    neutral.brow_height = median(brow);
    neutral.mouth_width = median(width);
    neutral.eye_opening = median(opening);
  }
  int either = 0, both = 0;
  for (const auto& [r, t] : au_frames) {
    const AuProxies p = au_proxies(r, neutral);
    const auto add = [](F1& f, bool tracker, bool truth) {
      if (tracker && truth) ++f.true_pos;
      else if (tracker) ++f.false_pos;
      else if (truth) ++f.false_neg;
      else ++f.true_neg;
    };
    add(s.au2, t.au2 != 0, p.au2);
    add(s.au4, t.au4 != 0, p.au4);
    add(s.au6, t.au6 != 0, p.au6);
    add(s.au12, t.au12 != 0, p.au12);
    either += (t.au6 != 0) || (t.au12 != 0);
    both += (t.au6 != 0) && (t.au12 != 0);
  }
  s.au6_with_au12 = either ? double(both) / either : kNaN;
  s.coverage = s.reference_frames ? double(s.scored_frames) / s.reference_frames : kNaN;
  s.eye_median_es = median(eye_err);
  s.eye_p95_es = percentile(eye_err, 95);
  s.eye_within_010 = s.reference_frames ? double(within) / s.reference_frames : kNaN;
  s.roll_median_deg = median(roll_err);
  s.roll_bias_deg = median(roll_signed);
  s.roll_gain = slope(roll_r, roll_t);
  s.yaw_r = pearson(yaw_t, yaw_r);
  s.pitch_r = pearson(pitch_t, pitch_r);
  s.mouth_r = pearson(mouth_t, mouth_r);
  s.yaw_gain = slope(yaw_r, yaw_t);
  s.yaw_nose_ceiling_r = pearson(nose_cue, yaw_r);
  s.pitch_gain = slope(pitch_r, pitch_t);
  s.yaw_range_deg = 0.5 * (percentile(all_yaw, 95) - percentile(all_yaw, 5));
  s.pitch_range_deg = 0.5 * (percentile(all_pitch, 95) - percentile(all_pitch, 5));
  s.pitch_no_chin_r = pearson(pitch5_t, pitch5_r);
  s.pitch_no_chin_gain = slope(pitch5_r, pitch5_t);
  s.pitch_no_chin_range_deg = 0.5 * (percentile(all_pitch5, 95) - percentile(all_pitch5, 5));
  return s;
}

}  // namespace faceover::tracker_reference
