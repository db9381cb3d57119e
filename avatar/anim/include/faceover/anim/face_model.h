// faceover/anim/face_model.h — the wireframe face that "renders" FACS action units
// into MPEG-4 feature-point displacements (paper §3.2.4).
//
// The paper used "a slight variant" of Ahlberg's CANDIDE-3: a wireframe whose
// vertices carry the MPEG-4 FDPs and whose action units are 3-D vertex displacements,
// so the unseen depth of each AU is known. faceover ships its own such model
// (builtin_face_model()): every one of the 84 FDPs placed on an average adult face in
// millimetres (from anthropometric proportions, not copied from CANDIDE), triangulated
// in its frontal projection, with authored 3-D displacements for AU1, AU2, AU4, AU6,
// AU9, AU12, AU16 (the paper's "lip pucker"), AU20, AU26 and AU45 (blink). How each
// was authored is in docs/animation.md.
//
// Users can load their own model from a CANDIDE-style .wfm file (read_wfm): vertex,
// face, animation-unit and shape-unit lists as Ahlberg's report Appendix D defines.
// face_model_from_wfm() maps a 113-vertex CANDIDE-3 topology to the FDPs (Ahlberg's
// Appendix A/B vertex numbers), takes each AUV whose name says "(AUn...)" as FACS AU n,
// and synthesises any AU the file lacks (CANDIDE-3.1.6 lacks AU1, AU6, AU12, AU16)
// from the file's own FAP units (e.g. AU12 = lip corners up and out, cheeks up).
//
// Units: a model's own units (mm for the built-in one); axes +x face's left, +y up,
// +z out of the face. Threading: immutable after construction; share freely.
// Errors: faceover::Error naming the file, line and what is wrong.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "faceover/mpeg4/fapu.h"

namespace faceover::anim {

/// A vertex moved by an action unit at full activation (model units).
struct VertexDisplacement {
  int vertex = 0;
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();
};

/// FACS AUs a FaceModel is expected to implement: the tracked ones plus AU1 (idle
/// brows) and AU45 (blink).
inline constexpr std::array<int, 10> kModelAus = {1, 2, 4, 6, 9, 12, 16, 20, 26, 45};

class FaceModel {
 public:
  std::string name;
  std::vector<Eigen::Vector3d> vertices;            ///< neutral shape
  std::vector<std::array<int, 3>> triangles;        ///< wireframe faces (vertex indices)
  /// Vertices whose mean is each FDP (dense index); empty = FDP not on this model.
  std::array<std::vector<int>, mpeg4::kFdpCount> fdp_vertices;
  /// FACS AU number → displacement at activation 1.
  std::map<int, std::vector<VertexDisplacement>> actions;

  /// Neutral FDP positions (means of fdp_vertices).
  [[nodiscard]] mpeg4::FdpPositions neutral_fdps() const;
  /// FAPU measured on the neutral model. Throws if a needed FDP is missing.
  [[nodiscard]] mpeg4::Fapu fapu() const;
  /// Displacement of every FDP under AU `au` at activation 1 (zero where unaffected or
  /// absent). Throws faceover::Error if the model lacks the AU.
  [[nodiscard]] std::array<Eigen::Vector3d, mpeg4::kFdpCount> fdp_displacements(int au) const;
  /// Throws faceover::Error naming the first inconsistency (vertex index out of range,
  /// a tracked AU missing, FAPU not measurable).
  void validate() const;
};

/// The project's own model (see the header comment). Built once; returns a copy.
[[nodiscard]] FaceModel builtin_face_model();

/// A parsed .wfm file (Ahlberg 2001, Appendix D).
struct WfmFile {
  struct Unit {
    std::string name;                 ///< first comment line of the block ("AUV5   Outer brow raiser (AU2)")
    std::string fapu;                 ///< second comment line if it names a FAPU (MNS/MW/ENS/ES/IRISD), else ""
    std::vector<VertexDisplacement> moves;
  };
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  std::vector<Unit> animation_units;
  std::vector<Unit> shape_units;
};

/// Reads a .wfm file. Throws faceover::Error naming the file, line and expectation.
[[nodiscard]] WfmFile read_wfm(const std::filesystem::path& path);
[[nodiscard]] WfmFile parse_wfm(const std::string& text, const std::string& source_name);

/// Ahlberg's CANDIDE-3 vertex numbers for each FDP (Appendix A/B), as a dense-index
/// table; FDPs with no CANDIDE vertex are empty. 10.7/10.8 follow faceover's sides.
[[nodiscard]] const std::array<std::vector<int>, mpeg4::kFdpCount>& candide3_fdp_vertices();

/// Builds a FaceModel from a .wfm. `fdp_vertices` defaults to the CANDIDE-3 map
/// (which needs >= 113 vertices). Throws faceover::Error if the model cannot carry
/// the FDPs the FAPU need, or an AU can be neither read nor synthesised.
[[nodiscard]] FaceModel face_model_from_wfm(
    const WfmFile& wfm, const std::string& name,
    const std::optional<std::array<std::vector<int>, mpeg4::kFdpCount>>& fdp_vertices = std::nullopt);

}  // namespace faceover::anim
