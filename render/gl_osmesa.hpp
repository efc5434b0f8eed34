// Internal: the OpenGL side of the renderer (an OSMesa context drawing triangle batches).
// Only std, Eigen and project types here; the GL and OSMesa headers stay in gl_osmesa.cpp.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "render/image.hpp"
#include "render/scene.hpp"

namespace upanel::render {

/// How a batch of triangles is drawn.
enum class BatchMode {
  Opaque,       ///< lit, depth-tested and written (bodies)
  Translucent,  ///< lit, blended over what is behind, depth-tested, not written (wake sheets)
  EdgesOnly,    ///< only the panel edges, unlit, as anti-aliased lines of the panel colour (filaments)
};

struct GlBatch {
  const TriangleMesh* mesh = nullptr;
  BatchMode mode = BatchMode::Opaque;
  bool edges = false;                           ///< draw panel edges (always true for EdgesOnly)
  float edge_width_px = 1.0f;                   ///< full width of an edge line [pixels]
  Eigen::Vector3f edge_tint{0.0f, 0.0f, 0.0f};  ///< colour edges are pulled towards
  float edge_tint_amount = 0.5f;                ///< 0 = edge in the panel colour, 1 = edge_tint
  float edge_alpha = 1.0f;                      ///< opacity of edges in Translucent mode
};

struct GlFrame {
  int width = 320;
  int height = 240;
  int samples = 4;  ///< MSAA samples; <= 1 disables multisampling; clamped to the driver's maximum
  Eigen::Vector3f background{1.0f, 1.0f, 1.0f};
  /// The batches draw only in the columns [0, scene_width) [pixels]; the rest keeps the
  /// background (the colour bars' strip). 0 or ≥ width: every column.
  int scene_width = 0;
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();        ///< (origin-shifted) world → view
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();  ///< view → clip
  std::vector<GlBatch> batches;                              ///< drawn in order
};

/// An offscreen OpenGL core-profile context on OSMesa (llvmpipe), with multisampled
/// framebuffers sized on demand. Not shareable between threads.
class GlContext {
 public:
  /// Creates the context: the highest core profile of 4.5, 4.3, 4.1, 3.3 that OSMesa offers.
  /// Throws RenderError when none can be created or the shaders do not compile.
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Draws the batches and reads the pixels back (top row first). Throws RenderError on a GL error.
  [[nodiscard]] Image draw(const GlFrame& frame);

  /// GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  [[nodiscard]] const std::string& version() const;
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  [[nodiscard]] const std::string& renderer() const;
  /// GL_MAX_SAMPLES of the context.
  [[nodiscard]] int max_samples() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace upanel::render
