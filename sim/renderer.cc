#include "sim/renderer.h"

#include <GL/gl.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/common/check.h"
#include "sim/gl_context.h"
#include "sim/labels.h"
#include "sim/mujoco_internal.h"

namespace nbv::sim {
namespace {

// Clip planes of every render. Depth resolution at z is about z^2 / (near * 2^24): 1.2 um at 1 m.
constexpr double kNearM = 0.05;
constexpr double kFarM = 20.0;

}  // namespace

struct Renderer::Impl {
  const World* world = nullptr;
  const mjModel* model = nullptr;
  std::unique_ptr<GlContext> gl;
  mjData* data = nullptr;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  std::vector<unsigned char> rgb_buffer;
  std::vector<float> depth_buffer;

  ~Impl() {
    if (gl) {
      gl->MakeCurrent();
      mjr_freeContext(&context);
      mjv_freeScene(&scene);
    }
    if (data) mj_deleteData(data);
  }

  // Updates the scene and places the GL camera at the optical frame T_W_C with intrinsics k.
  void Prepare(const Pose& T_W_C, const Intrinsics& k) {
    NBV_CHECK_MSG(k.width <= model->vis.global.offwidth && k.height <= model->vis.global.offheight,
                  "image larger than the offscreen buffer");
    NBV_CHECK_MSG(std::abs(k.fx - k.fy) < 1e-6 * k.fx, "MuJoCo renders square pixels only");
    gl->MakeCurrent();
    mjv_updateScene(model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
    const Eigen::Vector3d eye = T_W_C.translation();
    const Eigen::Vector3d forward = T_W_C.linear().col(2);
    const Eigen::Vector3d up = -T_W_C.linear().col(1);
    CullOutsideFrustum(T_W_C, k);
    for (auto& cam : scene.camera) {
      for (int i = 0; i < 3; ++i) {
        cam.pos[i] = static_cast<float>(eye[i]);
        cam.forward[i] = static_cast<float>(forward[i]);
        cam.up[i] = static_cast<float>(up[i]);
      }
      cam.frustum_near = static_cast<float>(kNearM);
      cam.frustum_far = static_cast<float>(kFarM);
      cam.frustum_top = static_cast<float>(kNearM * k.cy / k.fy);
      cam.frustum_bottom = static_cast<float>(-kNearM * (k.height - k.cy) / k.fy);
      cam.frustum_center = static_cast<float>(kNearM * (k.width / 2.0 - k.cx) / k.fx);
    }
  }

  // Drops the scene geoms whose bounding sphere lies outside the view frustum: llvmpipe transforms
  // every vertex it is given, and most of a large scene is out of view.
  void CullOutsideFrustum(const Pose& T_W_C, const Intrinsics& k) {
    const Eigen::Matrix3d R_C_W = T_W_C.linear().transpose();
    const Eigen::Vector3d t_W = T_W_C.translation();
    // Inward normals of the four side planes through the optical centre, in the camera frame.
    const double left = k.cx / k.fx, right = (k.width - k.cx) / k.fx;
    const double top = k.cy / k.fy, bottom = (k.height - k.cy) / k.fy;
    const Eigen::Vector3d normals[4] = {
        Eigen::Vector3d(1, 0, left).normalized(), Eigen::Vector3d(-1, 0, right).normalized(),
        Eigen::Vector3d(0, 1, top).normalized(), Eigen::Vector3d(0, -1, bottom).normalized()};
    int kept = 0;
    for (int i = 0; i < scene.ngeom; ++i) {
      const mjvGeom& g = scene.geoms[i];
      bool visible = true;
      if (g.objtype == mjOBJ_GEOM && g.objid >= 0 && model->geom_type[g.objid] != mjGEOM_PLANE) {
        const double radius = model->geom_rbound[g.objid];
        const Eigen::Vector3d p_C = R_C_W * (Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]) - t_W);
        visible = p_C.z() > kNearM - radius && p_C.z() < kFarM + radius;
        for (const auto& n : normals) visible = visible && n.dot(p_C) > -radius;
      }
      if (visible) scene.geoms[kept++] = g;
    }
    scene.ngeom = kept;
  }

  // Renders and reads back; rows come bottom-up from GL and are flipped here. Without want_rgb
  // the pass writes no colour and has no lights: llvmpipe then shades less per vertex and per
  // fragment, and the depth buffer, a function of the geometry alone, is the same bit for bit
  // (DepthPassTest.GivesTheColourPassDepth).
  void Draw(const Intrinsics& k, bool want_rgb, bool want_depth) {
    const mjrRect viewport = {0, 0, k.width, k.height};
    if (!want_rgb) {
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      scene.nlight = 0;  // Prepare's mjv_updateScene puts the lights back for the next pass
    }
    mjr_render(viewport, &scene, &context);
    if (!want_rgb) glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    rgb_buffer.resize(static_cast<size_t>(k.width) * k.height * 3);
    depth_buffer.resize(static_cast<size_t>(k.width) * k.height);
    mjr_readPixels(want_rgb ? rgb_buffer.data() : nullptr,
                   want_depth ? depth_buffer.data() : nullptr, viewport, &context);
  }

  RgbImage ReadRgb(const Intrinsics& k) const {
    RgbImage rgb(k.width, k.height, 3);
    for (int v = 0; v < k.height; ++v) {
      const unsigned char* row =
          rgb_buffer.data() + static_cast<size_t>(k.height - 1 - v) * k.width * 3;
      std::copy(row, row + static_cast<size_t>(k.width) * 3, &rgb.at(0, v, 0));
    }
    return rgb;
  }

  DepthImage ReadDepth(const Intrinsics& k) const {
    DepthImage depth(k.width, k.height);
    const double ratio = 1.0 - kNearM / kFarM;
    for (int v = 0; v < k.height; ++v) {
      const float* row = depth_buffer.data() + static_cast<size_t>(k.height - 1 - v) * k.width;
      for (int u = 0; u < k.width; ++u) {
        const double d = row[u];
        depth.at(u, v) = d >= 1.0 ? 0.0f : static_cast<float>(kNearM / (1.0 - d * ratio));
      }
    }
    return depth;
  }
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

std::unique_ptr<Renderer> Renderer::Create(const World& world) {
  auto impl = std::make_unique<Impl>();
  impl->world = &world;
  impl->model = internal::Model(world);
  const mjModel* m = impl->model;
  impl->gl = CreateOsMesaContext(m->vis.global.offwidth, m->vis.global.offheight,
                                 world.scenario().config.render.llvmpipe_threads);
  impl->data = mj_makeData(m);
  if (!impl->data) throw std::runtime_error("mj_makeData failed");
  mjv_defaultOption(&impl->option);
  mjv_defaultCamera(&impl->camera);
  mjv_defaultScene(&impl->scene);
  mjr_defaultContext(&impl->context);
  mjv_makeScene(m, &impl->scene, m->ngeom + 64);
  mjr_makeContext(m, &impl->context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &impl->context);
  if (impl->context.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("MuJoCo offscreen framebuffer is not available");
  }
  // Collision geometry (group 3) is never drawn.
  for (int g = 0; g < mjNGROUP; ++g) impl->option.geomgroup[g] = g < 3 ? 1 : 0;
  auto renderer = std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
  renderer->SetJoints(world.HomeJoints());
  return renderer;
}

void Renderer::SetJoints(const Eigen::VectorXd& q) {
  NBV_CHECK(q.size() == impl_->model->nq);
  for (int i = 0; i < impl_->model->nq; ++i) impl_->data->qpos[i] = q[i];
  mj_kinematics(impl_->model, impl_->data);
  mj_camlight(impl_->model, impl_->data);
}

RenderResult Renderer::Render(const Pose& T_W_C, const Intrinsics& k) {
  impl_->Prepare(T_W_C, k);
  impl_->Draw(k, true, true);
  RenderResult result;
  result.rgb = impl_->ReadRgb(k);
  result.depth = impl_->ReadDepth(k);
  return result;
}

DepthImage Renderer::RenderDepth(const Pose& T_W_C, const Intrinsics& k) {
  impl_->Prepare(T_W_C, k);
  impl_->Draw(k, false, true);
  return impl_->ReadDepth(k);
}

LabelImage Renderer::RenderLabels(const Pose& T_W_C, const Intrinsics& k) {
  impl_->Prepare(T_W_C, k);
  mjvScene& scene = impl_->scene;
  // Segment id of each scene geom -> ground-truth label of its model geom.
  const std::vector<int>& geom_labels = internal::GeomLabels(*impl_->world);
  std::vector<int> label_of_segment;
  for (int i = 0; i < scene.ngeom; ++i) {
    const mjvGeom& g = scene.geoms[i];
    if (g.segid < 0) continue;
    if (g.segid >= static_cast<int>(label_of_segment.size())) {
      label_of_segment.resize(g.segid + 1, labels::kBackground);
    }
    label_of_segment[g.segid] =
        (g.objtype == mjOBJ_GEOM && g.objid >= 0) ? geom_labels[g.objid] : labels::kBackground;
  }
  scene.flags[mjRND_SEGMENT] = 1;
  scene.flags[mjRND_IDCOLOR] = 1;
  impl_->Draw(k, true, false);
  scene.flags[mjRND_SEGMENT] = 0;
  scene.flags[mjRND_IDCOLOR] = 0;
  LabelImage out(k.width, k.height);
  const RgbImage ids = impl_->ReadRgb(k);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const int id = ids.at(u, v, 0) + 256 * ids.at(u, v, 1) + 65536 * ids.at(u, v, 2);
      const int segment = id - 1;
      out.at(u, v) = (segment >= 0 && segment < static_cast<int>(label_of_segment.size()))
                         ? label_of_segment[segment]
                         : labels::kBackground;
    }
  }
  return out;
}

std::string Renderer::Description() const { return impl_->gl->Description(); }

}  // namespace nbv::sim
