// libmoire_oiio.so: everything moire does with OpenImageIO, behind oiio_module.hpp's plain
// interface. Built as a MODULE library that only `moire` (through oiio_loader) opens.
#include "io/oiio_module.hpp"

#include <algorithm>
#include <cstring>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

namespace moire::oiio {
namespace {

// Keep alpha unassociated: OIIO premultiplies PNG colour by alpha on read unless told otherwise,
// but glTF textures are straight alpha (glTF 2.0 spec, 3.9.2).
OIIO::ImageSpec readerConfig() {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  return config;
}

std::string oiioError(const OIIO::ImageInput* in) {
  std::string e = in ? in->geterror() : std::string();
  if (e.empty()) e = OIIO::geterror();
  return e.empty() ? "unknown error" : e;
}

// OIIO 2.4's IOMemReader::pread checks `size + offset > buffer size` in size_t, so a negative
// offset wraps and passes, and it copies from before the buffer (a heap-buffer-overflow read
// found by tests/fuzz/fuzz_image.cpp: an EXR whose chunk offset table says -1, which OpenEXR
// seeks to). This reader clamps the range in signed terms and returns a short count, which the
// format readers report as a cut file.
class BoundedMemReader final : public OIIO::Filesystem::IOMemReader {
 public:
  BoundedMemReader(const void* buf, size_t size) : IOMemReader(buf, size) {}
  size_t pread(void* buf, size_t size, int64_t offset) override {
    const size_t n = m_buf.size();
    if (offset < 0 || static_cast<uint64_t>(offset) >= n || size == 0) return 0;
    const size_t count = std::min(size, n - static_cast<size_t>(offset));
    std::memcpy(buf, m_buf.data() + offset, count);
    return count;
  }
  size_t read(void* buf, size_t size) override {
    const size_t got = pread(buf, size, m_pos);
    m_pos += static_cast<int64_t>(got);
    return got;
  }
};

class OiioReader final : public Reader {
 public:
  // The memory reader (null for files) is destroyed after the ImageInput that reads through it.
  OiioReader(std::unique_ptr<BoundedMemReader> mem, std::unique_ptr<OIIO::ImageInput> in)
      : mem_(std::move(mem)), in_(std::move(in)) {}
  ~OiioReader() override {
    if (in_) in_->close();
  }
  Header header() const override {
    const OIIO::ImageSpec& s = in_->spec();
    Header h;
    h.width = s.width;
    h.height = s.height;
    h.channels = s.nchannels;
    switch (s.format.basetype) {
      case OIIO::TypeDesc::UINT8:
      case OIIO::TypeDesc::INT8:
        h.source = Source::Int8;
        break;
      case OIIO::TypeDesc::UINT16:
      case OIIO::TypeDesc::INT16:
        h.source = Source::Int16;
        break;
      case OIIO::TypeDesc::FLOAT:
      case OIIO::TypeDesc::HALF:
      case OIIO::TypeDesc::DOUBLE:
        h.source = Source::Float;
        break;
      default:
        h.source = Source::OtherInt;
    }
    return h;
  }
  bool read(Base base, void* dst) override {
    const OIIO::TypeDesc t = base == Base::U8    ? OIIO::TypeDesc::UINT8
                             : base == Base::U16 ? OIIO::TypeDesc::UINT16
                                                 : OIIO::TypeDesc::FLOAT;
    return in_->read_image(0, 0, 0, in_->spec().nchannels, t, dst);
  }
  std::string error() const override { return oiioError(in_.get()); }
  std::string attribute(const std::string& name) const override {
    return in_->spec().get_string_attribute(name);
  }

 private:
  std::unique_ptr<BoundedMemReader> mem_;
  std::unique_ptr<OIIO::ImageInput> in_;
};

std::unique_ptr<Reader> openMemory(const uint8_t* bytes, size_t size, const char* plugin,
                                   const std::string& name, std::string* error) {
  auto in = OIIO::ImageInput::create(plugin);
  if (!in) {
    *error = oiioError(nullptr);
    return nullptr;
  }
  if (!in->supports("ioproxy")) {
    *error = "OpenImageIO cannot read this format from memory";
    return nullptr;
  }
  // OIIO's readers find the proxy in the "oiio:ioproxy" config attribute (OIIO docs, "Custom I/O
  // proxies"); the name only appears in messages.
  auto mem = std::make_unique<BoundedMemReader>(bytes, size);
  OIIO::Filesystem::IOProxy* proxy = mem.get();
  OIIO::ImageSpec config = readerConfig();
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  OIIO::ImageSpec spec;
  if (!in->open(name, spec, config)) {
    *error = oiioError(in.get());
    return nullptr;
  }
  return std::make_unique<OiioReader>(std::move(mem), std::move(in));
}

std::unique_ptr<Reader> openFile(const std::string& path, const char* plugin, std::string* error) {
  auto in = OIIO::ImageInput::create(plugin);
  if (!in) {
    *error = oiioError(nullptr);
    return nullptr;
  }
  OIIO::ImageSpec spec;
  if (!in->open(path, spec, readerConfig())) {
    *error = oiioError(in.get());
    return nullptr;
  }
  return std::make_unique<OiioReader>(nullptr, std::move(in));
}

bool writeFloat(const std::string& path, const WriteSpec& ws, const float* pixels,
                std::string* error) {
  OIIO::ImageSpec spec(ws.width, ws.height, ws.channels, OIIO::TypeDesc::FLOAT);
  for (const auto& [k, v] : ws.intAttributes) spec.attribute(k, v);
  for (const auto& [k, v] : ws.stringAttributes) spec.attribute(k, v);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) {
    *error = OIIO::geterror();
    return false;
  }
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels)) {
    *error = out->geterror();
    out->close();
    return false;
  }
  if (!out->close()) {
    *error = out->geterror();
    return false;
  }
  return true;
}

bool compare(const float* a, const float* b, int width, int height, float threshold,
             CompareResult* out, std::string* error) {
  const OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::FLOAT);
  // ImageBufs wrapping the caller's memory: no copy, read-only use.
  const OIIO::ImageBuf A(spec, const_cast<float*>(a)), B(spec, const_cast<float*>(b));
  const auto r = OIIO::ImageBufAlgo::compare(A, B, threshold, threshold);
  // OIIO 2.4 sets CompareResults::error whenever a pixel fails the threshold, not only when the
  // comparison itself failed, so only the buffers' own errors count as errors here.
  if (A.has_error() || B.has_error()) {
    *error = A.geterror() + B.geterror();
    return false;
  }
  out->maxError = r.maxerror;
  out->meanError = r.meanerror;
  out->rmsError = r.rms_error;
  out->psnr = r.PSNR;
  out->failCount = static_cast<long long>(r.nfail);
  out->maxX = r.maxx;
  out->maxY = r.maxy;
  out->maxC = r.maxc;
  return true;
}

bool knowsExtension(const std::string& ext) {
  for (const auto& [format, exts] : OIIO::get_extension_map())
    if (std::find(exts.begin(), exts.end(), ext) != exts.end()) return true;
  return false;
}

const Api kApi{kAbiVersion, openMemory, openFile, writeFloat, compare, knowsExtension};

}  // namespace
}  // namespace moire::oiio

extern "C" __attribute__((visibility("default"))) const moire::oiio::Api* moire_oiio_api() {
  return &moire::oiio::kApi;
}
