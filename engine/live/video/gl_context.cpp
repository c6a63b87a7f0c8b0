#include "engine/live/video/gl_context.h"

#include <GL/osmesa.h>

#include <stdexcept>

namespace set::video {

GlContextRef GlContextRef::current() {
  GlContextRef ref;
  OSMesaContext c = OSMesaGetCurrentContext();
  if (!c) return ref;
  GLint w = 0, h = 0, format = 0;
  void* buffer = nullptr;
  if (!OSMesaGetColorBuffer(c, &w, &h, &format, &buffer)) return ref;
  ref.context_ = c;
  ref.buffer_ = buffer;
  ref.width_ = w;
  ref.height_ = h;
  ref.type_ = GL_UNSIGNED_BYTE;  // every context here is made with OSMESA_RGBA and a byte buffer
  return ref;
}

void GlContextRef::make_current() const {
  if (!context_) throw std::runtime_error("OSMesa: no GL context to make current");
  if (OSMesaGetCurrentContext() == context_) return;
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), buffer_, type_, width_, height_))
    throw std::runtime_error("OSMesa: could not make a GL context current again");
}

}  // namespace set::video
