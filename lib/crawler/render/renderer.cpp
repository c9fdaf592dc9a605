#include "crawler/render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace crawler::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Triangles as interleaved (normal, position) floats: GL_N3F_V3F.
struct Mesh {
  std::vector<float> data;
  void add(const Eigen::Vector3d& n, const Eigen::Vector3d& p) {
    data.insert(data.end(),
                {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()),
                 static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  // Counter-clockwise seen from where the normals point.
  void tri(const Eigen::Vector3d& na, const Eigen::Vector3d& a, const Eigen::Vector3d& nb,
           const Eigen::Vector3d& b, const Eigen::Vector3d& nc, const Eigen::Vector3d& c) {
    add(na, a);
    add(nb, b);
    add(nc, c);
  }
  int vertexCount() const { return static_cast<int>(data.size() / 6); }
};

void addBox(Mesh& m, const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      // u, v span the face so that u x v = n
      Eigen::Vector3d u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
      u[(axis + 1) % 3] = 1.0;
      v[(axis + 2) % 3] = sign;
      const Eigen::Vector3d c = n.cwiseProduct(h);
      const Eigen::Vector3d du = u.cwiseProduct(h), dv = v.cwiseProduct(h);
      const Eigen::Vector3d p00 = c - du - dv, p10 = c + du - dv, p11 = c + du + dv,
                            p01 = c - du + dv;
      m.tri(n, p00, n, p10, n, p11);
      m.tri(n, p00, n, p11, n, p01);
    }
}

void addCylinder(Mesh& m, double r, double len, int segments) {
  const double hz = 0.5 * len;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ(), down = -up;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * kPi * i / segments, a1 = 2.0 * kPi * (i + 1) / segments;
    const Eigen::Vector3d n0(std::cos(a0), std::sin(a0), 0.0), n1(std::cos(a1), std::sin(a1), 0.0);
    const Eigen::Vector3d b0 = r * n0 - hz * up, b1 = r * n1 - hz * up;
    const Eigen::Vector3d t0 = r * n0 + hz * up, t1 = r * n1 + hz * up;
    m.tri(n0, b0, n1, b1, n1, t1);
    m.tri(n0, b0, n1, t1, n0, t0);
    m.tri(up, hz * up, up, t0, up, t1);
    m.tri(down, -hz * up, down, b1, down, b0);
  }
}

void addSphere(Mesh& m, double r, int slices, int stacks) {
  auto point = [&](int i, int j) {
    const double th = kPi * j / stacks;  // from +z down
    const double ph = 2.0 * kPi * i / slices;
    return Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const Eigen::Vector3d a = point(i, j), b = point(i, j + 1), c = point(i + 1, j + 1),
                            d = point(i + 1, j);
      if (j != 0) m.tri(a, r * a, b, r * b, d, r * d);
      if (j != stacks - 1) m.tri(b, r * b, c, r * c, d, r * d);
    }
}

// Flat-shaded: one normal per triangle (meshes from CAD are often faceted on purpose, and
// averaged normals smear sharp edges). Degenerate triangles are dropped.
void addTriangleMesh(Mesh& m, const robot::TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= nv || t[1] >= nv || t[2] >= nv) continue;
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 0.0)) continue;
    const Eigen::Vector3d u = n.normalized();
    m.tri(u, a, u, b, u, c);
  }
}

struct DrawItem {
  GLuint vbo = 0;
  int vertices = 0;
  Eigen::Vector4d rgba;
};

struct LinkDraw {
  std::vector<DrawItem> items;
};

// Ground texture: 10 x 10 checker squares with a darker line along two edges, i.e. one metre of
// ground at the default square size.
constexpr int kSquaresPerTexture = 10;
constexpr int kTexelsPerSquare = 64;

std::vector<std::uint8_t> groundTexture() {
  const int n = kSquaresPerTexture * kTexelsPerSquare;
  const int line = 3;  // texels
  std::vector<std::uint8_t> t(static_cast<std::size_t>(n) * n * 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool dark = ((x / kTexelsPerSquare) + (y / kTexelsPerSquare)) % 2 == 1;
      Rgb c = dark ? SceneColours::kGroundDark : SceneColours::kGroundLight;
      if (x < line || y < line) c = SceneColours::kGroundLine;
      std::memcpy(&t[(static_cast<std::size_t>(y) * n + x) * 3], c.data(), 3);
    }
  return t;
}

}  // namespace

void RenderOptions::validate() const {
  auto req = [](bool ok, const char* field, const std::string& why) {
    if (!ok) throw std::invalid_argument(std::string("RenderOptions.") + field + " " + why);
  };
  req(width >= 1 && width <= 8192, "width", "must be in 1..8192, got " + std::to_string(width));
  req(height >= 1 && height <= 8192, "height", "must be in 1..8192, got " + std::to_string(height));
  req(samples >= 1 && samples <= 16, "samples", "must be in 1..16, got " + std::to_string(samples));
  req(std::isfinite(checker_size) && checker_size > 0.0, "checker_size", "must be > 0");
}

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;             // OSMesa colour buffer (RGBA, bottom-up)
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0;  // multisampled, for the robot
  GLuint resolve_fbo = 0, resolve_tex = 0;      // single-sampled resolve target
  GLuint ground_tex = 0;
  int samples = 1;
  int root_link = 0;
  std::size_t link_count = 0;
  int skipped = 0;
  std::vector<LinkDraw> links;
  std::vector<Eigen::AlignedBox3d> link_boxes;  // of each link's visuals, in the link frame
  std::vector<std::uint8_t> readback;           // RGB bottom-up

  void makeTargets(int w, int h, int wanted);
  void makeGroundTexture();
  void uploadVisuals(const robot::RobotModel& model);
  void makeCurrent(int w, int h) {
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw RenderError("OSMesaMakeCurrent failed");
  }

  ~Impl() {
    if (!ctx) return;
    // The context must be current to free its objects.
    if (OSMesaGetCurrentContext() == ctx || !buffer.empty()) {
      OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, 1, 1);
      for (LinkDraw& l : links)
        for (DrawItem& d : l.items) glDeleteBuffers(1, &d.vbo);
      if (ground_tex) glDeleteTextures(1, &ground_tex);
      if (fbo) glDeleteFramebuffers(1, &fbo);
      if (colour_rb) glDeleteRenderbuffers(1, &colour_rb);
      if (resolve_fbo) glDeleteFramebuffers(1, &resolve_fbo);
      if (resolve_tex) glDeleteTextures(1, &resolve_tex);
      if (depth_rb) glDeleteRenderbuffers(1, &depth_rb);
    }
    OSMesaDestroyContext(ctx);
  }
};

// Multisampled off-screen framebuffer (`wanted` samples, at most GL_MAX_SAMPLES), resolved into
// the OSMesa buffer after drawing.
void Renderer::Impl::makeTargets(int w, int h, int wanted) {
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples = std::min(wanted, static_cast<int>(max_samples));
  if (samples > 1) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &colour_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
    glGenRenderbuffers(1, &depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("OSMesa: multisampled framebuffer incomplete (" +
                        std::to_string(samples) + " samples)");
    glGenTextures(1, &resolve_tex);
    glBindTexture(GL_TEXTURE_2D, resolve_tex);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, resolve_tex, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("OSMesa: resolve framebuffer incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
}

// The ground texture with mipmaps: far squares blend to grey instead of shimmering.
void Renderer::Impl::makeGroundTexture() {
  const std::vector<std::uint8_t> tex = groundTexture();
  const int tn = kSquaresPerTexture * kTexelsPerSquare;
  glGenTextures(1, &ground_tex);
  glBindTexture(GL_TEXTURE_2D, ground_tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, tn, tn, 0, GL_RGB, GL_UNSIGNED_BYTE, tex.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  // No anisotropic filtering: llvmpipe (Mesa 22.3) spent a minute on one 160x120 frame with
  // it, in texels near the horizon; trilinear mipmaps blur the far squares to grey instead.
  glBindTexture(GL_TEXTURE_2D, 0);
}

// One vertex buffer per visual, in its link's frame, and each link's bounding box.
void Renderer::Impl::uploadVisuals(const robot::RobotModel& model) {
  for (const robot::Link& link : model.links()) {
    LinkDraw ld;
    Eigen::AlignedBox3d box;
    for (const robot::Visual& vis : link.visuals) {
      Mesh m;
      const robot::Geometry& g = vis.geometry;
      switch (g.kind) {
        case robot::Geometry::Kind::Box:
          addBox(m, g.box_size);
          break;
        case robot::Geometry::Kind::Cylinder:
          addCylinder(m, g.radius, g.length, 40);
          break;
        case robot::Geometry::Kind::Sphere:
          addSphere(m, g.radius, 32, 20);
          break;
        case robot::Geometry::Kind::Mesh:
          if (!g.mesh || g.mesh->triangles.empty()) {
            ++skipped;
            continue;
          }
          addTriangleMesh(m, *g.mesh);
          break;
      }
      const Eigen::Matrix3d rot = vis.origin.linear();
      for (std::size_t i = 0; i < m.data.size(); i += 6) {
        const Eigen::Vector3d n =
            rot * Eigen::Vector3d(m.data[i], m.data[i + 1], m.data[i + 2]).cast<double>();
        const Eigen::Vector3d p =
            vis.origin * Eigen::Vector3d(m.data[i + 3], m.data[i + 4], m.data[i + 5]);
        for (int k = 0; k < 3; ++k) {
          m.data[i + static_cast<std::size_t>(k)] = static_cast<float>(n[k]);
          m.data[i + 3 + static_cast<std::size_t>(k)] = static_cast<float>(p[k]);
        }
      }
      for (std::size_t i = 0; i < m.data.size(); i += 6)
        box.extend(Eigen::Vector3d(m.data[i + 3], m.data[i + 4], m.data[i + 5]));
      DrawItem d;
      d.vertices = m.vertexCount();
      d.rgba = vis.rgba;
      glGenBuffers(1, &d.vbo);
      glBindBuffer(GL_ARRAY_BUFFER, d.vbo);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.data.size() * sizeof(float)),
                   m.data.data(), GL_STATIC_DRAW);
      ld.items.push_back(d);
    }
    links.push_back(std::move(ld));
    link_boxes.push_back(box);
  }
}

Renderer::Renderer(const robot::RobotModel& model, RenderOptions options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  options_.validate();
  Impl& im = *impl_;
  const int w = options_.width, h = options_.height;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         0,
                         0};
  im.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!im.ctx) throw RenderError("OSMesa: cannot create a GL 3.0 compatibility context");
  im.buffer.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  im.makeCurrent(w, h);
  im.root_link = model.rootLink();
  im.link_count = model.links().size();

  im.makeTargets(w, h, options_.samples);
  im.makeGroundTexture();
  im.uploadVisuals(model);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (glGetError() != GL_NO_ERROR) throw RenderError("OpenGL error while setting up the renderer");
}

Renderer::~Renderer() = default;

int Renderer::skippedVisuals() const {
  return impl_->skipped;
}

std::string Renderer::glDescription() const {
  impl_->makeCurrent(options_.width, options_.height);
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + ", OpenGL " + str(GL_VERSION) + ", " + std::to_string(impl_->samples) +
         "x MSAA";
}

View Renderer::view(const LinkPoses& poses, const Camera& camera) const {
  if (poses.size() != impl_->link_count)
    throw std::invalid_argument("Renderer: " + std::to_string(poses.size()) +
                                " link poses for a model of " + std::to_string(impl_->link_count) +
                                " links");
  return computeView(camera, poses[static_cast<std::size_t>(impl_->root_link)].translation(),
                     static_cast<double>(options_.width) / options_.height);
}

Image Renderer::render(const LinkPoses& poses, const Camera& camera) {
  Image out;
  render(poses, camera, &out);
  return out;
}

namespace {

void setColour(const Eigen::Vector4d& c) {
  glColor4d(c[0], c[1], c[2], c[3]);
}

void drawItems(const std::vector<DrawItem>& items, bool colours, bool translucent_pass) {
  for (const DrawItem& d : items) {
    const bool translucent = d.rgba[3] < 1.0;
    if (colours && translucent != translucent_pass) continue;
    if (colours) setColour(d.rgba);
    glBindBuffer(GL_ARRAY_BUFFER, d.vbo);
    glInterleavedArrays(GL_N3F_V3F, 0, nullptr);
    glDrawArrays(GL_TRIANGLES, 0, d.vertices);
  }
}

void drawLinks(const std::vector<LinkDraw>& links, const LinkPoses& poses, bool colours,
               bool translucent_pass) {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].items.empty()) continue;
    glPushMatrix();
    const Eigen::Matrix4d m = poses[i].matrix();
    glMultMatrixd(m.data());
    drawItems(links[i].items, colours, translucent_pass);
    glPopMatrix();
  }
}

void lightDir(GLenum light, const Eigen::Vector3d& towards_light) {
  const Eigen::Vector3d d = towards_light.normalized();
  const GLfloat p[4] = {static_cast<GLfloat>(d.x()), static_cast<GLfloat>(d.y()),
                        static_cast<GLfloat>(d.z()), 0.0f};
  glLightfv(light, GL_POSITION, p);
}

}  // namespace

namespace {

// The robot's screen rectangle (GL pixels, bottom-up, padded, clipped to the viewport) from its
// links' boxes; the whole viewport when a corner is behind the eye. False when off-screen.
bool robotRect(const Renderer::Impl& im, const LinkPoses& poses, const View& v, int w, int h,
               int rect[4]) {
  const Eigen::Matrix4d pv = v.projection * v.view;
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  bool any = false, whole = false;
  for (std::size_t i = 0; i < im.link_boxes.size() && !whole; ++i) {
    const Eigen::AlignedBox3d& b = im.link_boxes[i];
    if (b.isEmpty()) continue;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner = b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
      const Eigen::Vector4d c = pv * (poses[i] * corner).homogeneous();
      if (c.w() <= 1e-9) {
        whole = true;
        break;
      }
      const double px = (c.x() / c.w() + 1.0) * 0.5 * w, py = (c.y() / c.w() + 1.0) * 0.5 * h;
      x0 = std::min(x0, px);
      y0 = std::min(y0, py);
      x1 = std::max(x1, px);
      y1 = std::max(y1, py);
      any = true;
    }
  }
  if (whole) {
    rect[0] = 0, rect[1] = 0, rect[2] = w, rect[3] = h;
    return true;
  }
  if (!any) return false;
  const int pad = 2;
  const int ix0 = std::max(0, static_cast<int>(std::floor(std::max(x0, -1.0))) - pad);
  const int iy0 = std::max(0, static_cast<int>(std::floor(std::max(y0, -1.0))) - pad);
  const int ix1 = std::min(w, static_cast<int>(std::ceil(std::min(x1, w + 1.0))) + pad);
  const int iy1 = std::min(h, static_cast<int>(std::ceil(std::min(y1, h + 1.0))) + pad);
  if (ix1 <= ix0 || iy1 <= iy0) return false;
  rect[0] = ix0, rect[1] = iy0, rect[2] = ix1 - ix0, rect[3] = iy1 - iy0;
  return true;
}

// The stages of Renderer::render, in its order.

const Eigen::Vector3f kZenith(0.50f, 0.66f, 0.86f), kHorizon(0.86f, 0.90f, 0.95f);
// Lights are fixed in the world: key from above, behind the camera's side; weak fill opposite.
const Eigen::Vector3d kKey(-0.35, -0.55, 1.0), kFill(0.6, 0.7, 0.45);

void drawSky(const View& v) {
  const Eigen::Vector3f& zenith = kZenith;
  const Eigen::Vector3f& horizon = kHorizon;
  // Sky: cleared to the horizon colour (also what shows beyond the ground's far edge), then a
  // gradient quad above the horizon only (the projected far point straight ahead): pixels
  // below it are the ground's, and filling them twice costs llvmpipe time.
  glClearColor(horizon.x(), horizon.y(), horizon.z(), 1.f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  {
    Eigen::Vector3d ahead = v.center - v.eye;
    ahead.z() = 0.0;
    const Eigen::Vector4d clip =
        v.projection * v.view * (v.eye + 1e4 * ahead.normalized()).homogeneous();
    const float hy = static_cast<float>(std::clamp(clip.y() / clip.w(), -1.0, 1.0));
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    if (hy < 1.f) {
      glBegin(GL_QUADS);
      glColor3f(horizon.x(), horizon.y(), horizon.z());
      glVertex2f(-1.f, hy);
      glVertex2f(1.f, hy);
      glColor3f(zenith.x(), zenith.y(), zenith.z());
      glVertex2f(1.f, 1.f);
      glVertex2f(-1.f, 1.f);
      glEnd();
    }
  }
}

void setLightsAndFog(const RenderOptions& o, const Camera& camera) {
  const Eigen::Vector3d& key = kKey;
  const Eigen::Vector3d& fill = kFill;
  const Eigen::Vector3f& horizon = kHorizon;
  // Lights are fixed in the world: key from above, behind the camera's side; weak fill opposite.
  if (o.lighting) {
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    const GLfloat ambient[4] = {0.30f, 0.30f, 0.32f, 1.f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
    const GLfloat key_diffuse[4] = {0.68f, 0.67f, 0.64f, 1.f},
                  key_spec[4] = {0.35f, 0.35f, 0.35f, 1.f};
    const GLfloat fill_diffuse[4] = {0.22f, 0.23f, 0.26f, 1.f}, none[4] = {0.f, 0.f, 0.f, 1.f};
    glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, key_spec);
    glLightfv(GL_LIGHT0, GL_AMBIENT, none);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
    glLightfv(GL_LIGHT1, GL_SPECULAR, none);
    glLightfv(GL_LIGHT1, GL_AMBIENT, none);
    lightDir(GL_LIGHT0, key);
    lightDir(GL_LIGHT1, fill);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  }
  if (o.fog) {
    glEnable(GL_FOG);
    const GLfloat fog_colour[4] = {horizon.x(), horizon.y(), horizon.z(), 1.f};
    glFogfv(GL_FOG_COLOR, fog_colour);
    glFogi(GL_FOG_MODE, GL_LINEAR);
    glFogf(GL_FOG_START, static_cast<GLfloat>(camera.distance * 2.5));
    glFogf(GL_FOG_END, static_cast<GLfloat>(camera.distance * 2.5 + 10.0));
  }
}

void drawGround(const Renderer::Impl& im, const RenderOptions& o, const Camera& camera,
                const View& v) {
  // Ground: one textured quad around the look-at point, texture coordinates from world x, y.
  {
    const GLfloat no_spec[4] = {0.f, 0.f, 0.f, 1.f};
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, no_spec);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, im.ground_tex);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, o.lighting ? GL_MODULATE : GL_REPLACE);
    const double period = o.checker_size * kSquaresPerTexture;  // [m] per texture repeat
    const double half = std::max(30.0, camera.distance * 10.0);
    const double cx = std::floor(v.center.x()), cy = std::floor(v.center.y());
    glColor3f(1.f, 1.f, 1.f);
    glNormal3f(0.f, 0.f, 1.f);
    // Tiles of a few metres, not one huge quad: llvmpipe fogged a single clipped quad whose
    // corners lie far behind the eye uniformly (as if at the far corners' distance).
    // Fog depth is given explicitly as the signed view depth, which interpolates exactly.
    glFogi(GL_FOG_COORD_SRC, GL_FOG_COORD);
    const int tiles = 30;
    const double step = 2.0 * half / tiles;
    glBegin(GL_QUADS);
    for (int i = 0; i < tiles; ++i)
      for (int j = 0; j < tiles; ++j) {
        const double x0 = cx - half + i * step, y0 = cy - half + j * step;
        const double xs[4] = {x0, x0 + step, x0 + step, x0};
        const double ys[4] = {y0, y0, y0 + step, y0 + step};
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector4d eye = v.view * Eigen::Vector4d(xs[k], ys[k], 0.0, 1.0);
          glFogCoordd(-eye.z());
          glTexCoord2d(xs[k] / period, ys[k] / period);
          glVertex3d(xs[k], ys[k], 0.0);
        }
      }
    glEnd();
    glFogi(GL_FOG_COORD_SRC, GL_FRAGMENT_DEPTH);
    glDisable(GL_TEXTURE_2D);
  }
}

void drawShadows(const Renderer::Impl& im, const RenderOptions& o, const LinkPoses& poses) {
  const Eigen::Vector3d& key = kKey;
  // Planar shadows: the robot squashed onto z = 0 along the key light, darkening each ground
  // pixel once (stencil), drawn before the robot so the robot covers its own shadow.
  if (o.shadows && o.lighting) {
    const Eigen::Vector3d l = key.normalized();
    Eigen::Matrix4d s = Eigen::Matrix4d::Identity();
    s(0, 2) = -l.x() / l.z();
    s(1, 2) = -l.y() / l.z();
    s(2, 2) = 0.0;
    glDisable(GL_LIGHTING);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glColor4f(0.05f, 0.06f, 0.10f, 0.38f);
    glPushMatrix();
    glMultMatrixd(s.data());
    drawLinks(im.links, poses, false, false);
    glPopMatrix();
    glDisable(GL_BLEND);
    glDisable(GL_STENCIL_TEST);
    glEnable(GL_DEPTH_TEST);
    if (o.lighting) glEnable(GL_LIGHTING);
  }
}

void drawRobotLayer(Renderer::Impl& im, const RenderOptions& o, const LinkPoses& poses,
                    const View& v, int w, int h) {
  // The robot. Without multisampling: straight into the picture, depth-tested against the
  // ground. With it: only the robot goes through the multisampled buffer, cleared to
  // transparent inside the robot's screen rectangle, and the resolved, premultiplied result is
  // blended over the single-sampled sky and ground. The ground needs no multisampling (its
  // texture is mipmap-filtered) and it covers most pixels, so this keeps the cost of
  // anti-aliasing proportional to the robot's area on screen (about half the frame time at
  // 640x480, 4 samples, measured). The ground never hides the robot: the robot is above z = 0.
  if (o.lighting) {
    const GLfloat spec[4] = {0.6f, 0.6f, 0.6f, 1.f};
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, spec);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40.f);
  }
  auto drawRobot = [&] {
    glEnable(GL_DEPTH_TEST);
    drawLinks(im.links, poses, true, false);
    glEnable(GL_BLEND);
    // Premultiplied alpha into the transparent buffer; the ordinary "over" elsewhere.
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    drawLinks(im.links, poses, true, true);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisableClientState(GL_VERTEX_ARRAY);
    glDisableClientState(GL_NORMAL_ARRAY);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  };
  if (!im.fbo) {
    drawRobot();
  } else {
    int rect[4];  // x, y, width, height in GL pixels (bottom-up)
    if (robotRect(im, poses, v, w, h, rect)) {
      glBindFramebuffer(GL_FRAMEBUFFER, im.fbo);
      glEnable(GL_SCISSOR_TEST);
      glScissor(rect[0], rect[1], rect[2], rect[3]);
      glClearColor(0.f, 0.f, 0.f, 0.f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      drawRobot();
      glDisable(GL_SCISSOR_TEST);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, im.fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, im.resolve_fbo);
      const int x1 = rect[0] + rect[2], y1 = rect[1] + rect[3];
      glBlitFramebuffer(rect[0], rect[1], x1, y1, rect[0], rect[1], x1, y1, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      // Composite: one textured quad over the rectangle, texel for pixel.
      glDisable(GL_LIGHTING);
      glDisable(GL_FOG);
      glDisable(GL_DEPTH_TEST);
      glMatrixMode(GL_PROJECTION);
      glLoadIdentity();
      glOrtho(0.0, w, 0.0, h, -1.0, 1.0);
      glMatrixMode(GL_MODELVIEW);
      glLoadIdentity();
      glEnable(GL_TEXTURE_2D);
      glBindTexture(GL_TEXTURE_2D, im.resolve_tex);
      glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      const double u0 = double(rect[0]) / w, v0 = double(rect[1]) / h, u1 = double(x1) / w,
                   v1 = double(y1) / h;
      glBegin(GL_QUADS);
      glTexCoord2d(u0, v0);
      glVertex2i(rect[0], rect[1]);
      glTexCoord2d(u1, v0);
      glVertex2i(x1, rect[1]);
      glTexCoord2d(u1, v1);
      glVertex2i(x1, y1);
      glTexCoord2d(u0, v1);
      glVertex2i(rect[0], y1);
      glEnd();
      glDisable(GL_BLEND);
      glDisable(GL_TEXTURE_2D);
      glBindTexture(GL_TEXTURE_2D, 0);
    }
  }
}

void readBack(Renderer::Impl& im, int w, int h, Image* out) {
  // Read back (GL rows are bottom-up; Image rows top-down).
  if (out->width != w || out->height != h) *out = Image(w, h);
  im.readback.resize(out->rgb.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, im.readback.data());
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw RenderError("OpenGL error " + std::to_string(err) + " in render");
  const std::size_t rb = out->rowBytes();
  for (int y = 0; y < h; ++y)
    std::memcpy(out->row(y), im.readback.data() + static_cast<std::size_t>(h - 1 - y) * rb, rb);
}

}  // namespace

void Renderer::render(const LinkPoses& poses, const Camera& camera, Image* out) {
  const View v = view(poses, camera);
  Impl& im = *impl_;
  const int w = options_.width, h = options_.height;
  im.makeCurrent(w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_LIGHTING);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_FOG);
  glDisable(GL_CULL_FACE);
  glDepthMask(GL_TRUE);
  glShadeModel(GL_SMOOTH);
  if (im.samples > 1) glEnable(GL_MULTISAMPLE);
  drawSky(v);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(v.projection.data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(v.view.data());

  setLightsAndFog(options_, camera);
  drawGround(im, options_, camera, v);
  drawShadows(im, options_, poses);
  drawRobotLayer(im, options_, poses, v, w, h);
  readBack(im, w, h, out);
}

// A fixed base more than this many times the size of what moves on it is not framed whole.
constexpr double kBaseOutsize = 4.0;

Camera frameRobot(const robot::RobotModel& model, const LinkPoses& poses, Camera base,
                  double margin) {
  return frameRobot(model, std::vector<LinkPoses>{poses}, base, margin);
}

Camera frameRobot(const robot::RobotModel& model, const std::vector<LinkPoses>& pose_set,
                  Camera base, double margin) {
  if (!(margin > 0.0)) throw std::invalid_argument("frameRobot: margin must be > 0");
  if (pose_set.empty()) throw std::invalid_argument("frameRobot: no poses");
  for (const LinkPoses& poses : pose_set)
    if (poses.size() != model.links().size())
      throw std::invalid_argument("frameRobot: " + std::to_string(poses.size()) +
                                  " link poses for a model of " +
                                  std::to_string(model.links().size()) + " links");
  // the visuals' bounding box of the links `take` accepts, over every pose
  auto visualBox = [&](const auto& take) {
    Eigen::AlignedBox3d box;
    for (const LinkPoses& poses : pose_set)
      for (std::size_t i = 0; i < model.links().size(); ++i) {
        if (!take(static_cast<int>(i))) continue;
        for (const robot::Visual& vis : model.links()[i].visuals) {
          const robot::Geometry& g = vis.geometry;
          Eigen::Vector3d half = Eigen::Vector3d::Zero();  // of the visual's own bounding box
          switch (g.kind) {
            case robot::Geometry::Kind::Box:
              half = 0.5 * g.box_size;
              break;
            case robot::Geometry::Kind::Cylinder:
              half = Eigen::Vector3d(g.radius, g.radius, 0.5 * g.length);
              break;
            case robot::Geometry::Kind::Sphere:
              half = Eigen::Vector3d::Constant(g.radius);
              break;
            case robot::Geometry::Kind::Mesh:
              if (!g.mesh || g.mesh->vertices.empty()) continue;
              for (const Eigen::Vector3d& p : g.mesh->vertices)
                box.extend(poses[i] * vis.origin * p);
              continue;
          }
          const Eigen::Isometry3d to_world = poses[i] * vis.origin;
          for (int k = 0; k < 8; ++k) {
            const Eigen::Vector3d corner((k & 1) ? half.x() : -half.x(),
                                         (k & 2) ? half.y() : -half.y(),
                                         (k & 4) ? half.z() : -half.z());
            box.extend(to_world * corner);
          }
        }
      }
    return box;
  };
  Eigen::AlignedBox3d box = visualBox([](int) { return true; });
  // A fixed base can be far larger than what moves on it (a 30 m rail, a table): framed whole,
  // the moving robot is a few pixels. Then the moving links are framed, and the base only as
  // far as it is near them.
  if (model.fixedBase()) {
    const Eigen::AlignedBox3d moving = visualBox([&](int l) { return l != model.rootLink(); });
    if (!moving.isEmpty() && box.sizes().norm() > kBaseOutsize * moving.sizes().norm()) {
      const Eigen::Vector3d reach = Eigen::Vector3d::Constant(0.5 * moving.sizes().norm());
      box = moving;
      const Eigen::AlignedBox3d near(moving.min() - reach, moving.max() + reach);
      box.extend(visualBox([&](int l) { return l == model.rootLink(); }).intersection(near));
    }
  }
  const Eigen::Vector3d root =
      pose_set.front()[static_cast<std::size_t>(model.rootLink())].translation();
  if (box.isEmpty()) box.extend(root);
  const Eigen::Vector3d centre = box.center();
  const double radius = std::max(0.5 * box.sizes().norm(), 0.05);
  Camera c = base;
  if (c.mode == Camera::Mode::Follow)
    c.target = Eigen::Vector3d(centre.x() - root.x(), centre.y() - root.y(), centre.z());
  else
    c.target = centre;
  c.distance = margin * radius / std::sin(0.5 * c.fov_y * kPi / 180.0);
  return c;
}

LinkPoses restPoses(const robot::RobotModel& model, const Eigen::Isometry3d& root) {
  LinkPoses poses(model.links().size(), Eigen::Isometry3d::Identity());
  for (int li : model.topologicalLinks()) {
    const robot::Link& link = model.links()[static_cast<std::size_t>(li)];
    if (link.parent_joint < 0) {
      poses[static_cast<std::size_t>(li)] = root;
      continue;
    }
    const robot::Joint& j = model.joints()[static_cast<std::size_t>(link.parent_joint)];
    const double q = std::clamp(0.0, j.lower, j.upper);
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == robot::JointType::Revolute || j.type == robot::JointType::Continuous)
      motion.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
    else if (j.type == robot::JointType::Prismatic)
      motion.translation() = q * j.axis;
    poses[static_cast<std::size_t>(li)] =
        poses[static_cast<std::size_t>(j.parent_link)] * j.origin * motion;
  }
  return poses;
}

}  // namespace crawler::render
