#pragma once
// Several OSMesa contexts on one thread. engine/render's Renderer makes its context current when it
// is built and expects it to stay current; a recording with two renderers (side by side: each its
// own tracking camera) and a compositor switches between them with these handles.
namespace set::video {

class GlContextRef {
 public:
  // The context current on this thread now (and the buffer it is bound to); invalid if none.
  static GlContextRef current();
  bool valid() const { return context_ != nullptr; }
  // Makes it current again, with the same buffer. Throws std::runtime_error on failure.
  void make_current() const;

 private:
  void* context_ = nullptr;  // OSMesaContext
  void* buffer_ = nullptr;
  int width_ = 0, height_ = 0;
  unsigned type_ = 0;  // GLenum of the buffer's elements
};

}  // namespace set::video
