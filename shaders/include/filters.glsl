// Texture filters written in the shader (render.texture.filter_impl = shader): texelFetch on the
// mip levels of the combined image sampler (its VkSampler is not used), with the footprint from
// the coarse derivatives of the interpolated texture coordinate. The CPU reference implements
// the same set on its own in src/ref/filters.cpp; docs there give the formulas and sources.
// Texels come back decoded (sRGB to linear, spec "Texel Input Operations"), so every filter
// works in linear space.
#ifndef MOIRE_FILTERS_GLSL
#define MOIRE_FILTERS_GLSL

// moire::AddressMode, moire::BorderColor, moire::TextureFilter, moire::TextureDebug.
#define MOIRE_WRAP_REPEAT 0u
#define MOIRE_WRAP_MIRRORED_REPEAT 1u
#define MOIRE_WRAP_CLAMP_TO_EDGE 2u
#define MOIRE_WRAP_CLAMP_TO_BORDER 3u
#define MOIRE_WRAP_MIRROR_CLAMP_TO_EDGE 4u
#define MOIRE_FILTER_NEAREST 0u
#define MOIRE_FILTER_BILINEAR 1u
#define MOIRE_FILTER_TRILINEAR 2u
#define MOIRE_FILTER_ANISOTROPIC 3u
#define MOIRE_FILTER_EWA 4u
#define MOIRE_FILTER_ANISOTROPIC_LOD 6u  // 5 is ground_truth (CPU only)
#define MOIRE_DEBUG_NONE 0u
#define MOIRE_DEBUG_MIP_LEVEL 1u
#define MOIRE_DEBUG_ANISOTROPY 2u
#define MOIRE_DEBUG_TEXEL_DENSITY 3u

struct TexState {
  uint wrapU, wrapV, border;
  float bias, minLod, maxLod, maxAniso;
};

TexState texState(uvec4 mode, vec4 lod) {
  return TexState(mode.y & 15u, (mode.y >> 4) & 15u, (mode.y >> 8) & 15u, lod.x, lod.y, lod.z,
                  lod.w);
}

int mfFloorInt(float f) {
  if (isnan(f) || isinf(f)) return 0;
  return int(floor(clamp(f, -1073741824.0, 1073741824.0)));
}

// Spec "Wrapping Operation"; -1: a border texel. OpSDiv truncates toward zero, so the remainder
// is fixed up to be non-negative (GLSL's % is undefined for negative operands).
int mfMod(int i, int n) {
  int m = i - (i / n) * n;
  return m < 0 ? m + n : m;
}
int mfMirror(int k) {
  return k >= 0 ? k : -(1 + k);
}
int mfWrap(uint mode, int i, int n) {
  if (mode == MOIRE_WRAP_REPEAT) return mfMod(i, n);
  if (mode == MOIRE_WRAP_MIRRORED_REPEAT) return (n - 1) - mfMirror(mfMod(i, 2 * n) - n);
  if (mode == MOIRE_WRAP_CLAMP_TO_EDGE) return clamp(i, 0, n - 1);
  if (mode == MOIRE_WRAP_CLAMP_TO_BORDER) return (i < 0 || i >= n) ? -1 : i;
  return clamp(mfMirror(i), 0, n - 1);  // MIRROR_CLAMP_TO_EDGE
}
vec4 mfBorder(uint b) {
  return b == 0u ? vec4(0.0) : (b == 1u ? vec4(0.0, 0.0, 0.0, 1.0) : vec4(1.0));
}
vec4 mfTexel(sampler2D t, TexState s, int level, ivec2 size, int i, int j) {
  int wi = mfWrap(s.wrapU, i, size.x), wj = mfWrap(s.wrapV, j, size.y);
  if (wi < 0 || wj < 0) return mfBorder(s.border);  // spec "Texel Replacement"
  return texelFetch(t, ivec2(wi, wj), level);
}

// rho_x, rho_y: texels of level 0 per pixel step (spec "Scale Factor Operation").
vec2 mfRho(sampler2D t, vec2 ddx, vec2 ddy) {
  vec2 sz = vec2(textureSize(t, 0));
  return vec2(length(ddx * sz), length(ddy * sz));
}
float mfBiasClamp(TexState s, float lambdaBase) {
  float l = lambdaBase + s.bias;
  if (isnan(l)) l = 1.0e30;
  return clamp(l, s.minLod, s.maxLod);
}
float mfEta(vec2 rho, float maxAniso) {
  float mx = max(rho.x, rho.y), mn = min(rho.x, rho.y);
  if (!(mn > 0.0)) return mx > 0.0 ? maxAniso : 1.0;
  return min(mx / mn, maxAniso);
}

// Level sizes by the spec's rule (max(1, floor(w / 2^i)), "Image Miplevel Sizing") from level
// 0's: on lavapipe 22.3.6 textureSize(t, level) with a level that varies between invocations
// returned another level's size on some quads (texelFetch then read out of range: black quads).
ivec2 mfLevelSize(sampler2D t, int level) {
  return max(textureSize(t, 0) >> level, ivec2(1));
}

vec4 mfNearest(sampler2D t, TexState s, vec2 uv) {
  ivec2 sz = textureSize(t, 0);
  return mfTexel(t, s, 0, sz, mfFloorInt(uv.x * float(sz.x)), mfFloorInt(uv.y * float(sz.y)));
}

// Bilinear by the course's formulas: integer texel address i = floor(u * w - 1/2) and the
// fractional weight alpha = (u * w - 1/2) - i, texels addressed per the wrap mode.
vec4 mfBilinear(sampler2D t, TexState s, int level, vec2 uv) {
  ivec2 sz = mfLevelSize(t, level);
  float u = uv.x * float(sz.x) - 0.5, v = uv.y * float(sz.y) - 0.5;
  int i = mfFloorInt(u), j = mfFloorInt(v);
  float a = isinf(u) || isnan(u) ? 0.0 : u - floor(u);
  float b = isinf(v) || isnan(v) ? 0.0 : v - floor(v);
  vec4 t00 = mfTexel(t, s, level, sz, i, j), t10 = mfTexel(t, s, level, sz, i + 1, j);
  vec4 t01 = mfTexel(t, s, level, sz, i, j + 1), t11 = mfTexel(t, s, level, sz, i + 1, j + 1);
  vec4 top = t00 + a * (t10 - t00);
  vec4 bot = t01 + a * (t11 - t01);
  return top + b * (bot - top);
}

vec4 mfTrilinearAt(sampler2D t, TexState s, vec2 uv, float lambda) {
  int q = textureQueryLevels(t) - 1;
  if (!(lambda > 0.0)) return mfBilinear(t, s, 0, uv);
  float d = min(lambda, float(q));
  int hi = int(floor(d));
  int lo = min(hi + 1, q);
  float delta = d - float(hi);
  vec4 a = mfBilinear(t, s, hi, uv);
  vec4 b = mfBilinear(t, s, lo, uv);
  return a + delta * (b - a);
}

vec4 mfTrilinear(sampler2D t, TexState s, vec2 uv, vec2 ddx, vec2 ddy) {
  vec2 rho = mfRho(t, ddx, ddy);
  return mfTrilinearAt(t, s, uv, mfBiasClamp(s, log2(max(rho.x, rho.y))));
}

// The spec's example scheme ("Texel Anisotropic Filtering"): N = ceil(eta) trilinear probes
// along the major axis at lambda = log2(rho_max / eta).
vec4 mfAnisotropic(sampler2D t, TexState s, vec2 uv, vec2 ddx, vec2 ddy) {
  vec2 rho = mfRho(t, ddx, ddy);
  float eta = mfEta(rho, s.maxAniso);
  int n = max(1, int(ceil(eta)));
  float lambda = mfBiasClamp(s, log2(max(rho.x, rho.y) / eta));
  vec2 major = rho.x >= rho.y ? ddx : ddy;
  vec4 sum = vec4(0.0);
  for (int i = 0; i < n; ++i) {
    float k = (float(i) + 0.5) / float(n) - 0.5;
    sum += mfTrilinearAt(t, s, uv + k * major, lambda);
  }
  return sum / float(n);
}

// filter = anisotropic_lod: the same scheme (N = ceil(eta) probes along the major axis) with
// each probe one textureLod through the material's sampler (trilinear for a LINEAR / LINEAR /
// LINEAR one; resolveTexture turns its anisotropy off) at lambda_base = log2(rho_max / eta): the
// explicit Lod operand is lambda_base, the sampler adds its bias and clamps (spec
// "Level-of-Detail Operation"), as mfBiasClamp does for mfAnisotropic. One sampler call per
// probe instead of 8 texelFetch with wrap arithmetic; wrap, border and sRGB decode are the
// sampler's. llvmpipe runs the loop until the last lane of a SIMD group is done, so a group
// pays for its largest N (its pixels are neighbours: similar N).
vec4 mfAnisotropicLod(sampler2D t, TexState s, vec2 uv, vec2 ddx, vec2 ddy) {
  vec2 rho = mfRho(t, ddx, ddy);
  float eta = mfEta(rho, s.maxAniso);
  int n = max(1, int(ceil(eta)));
  float lodBase = log2(max(rho.x, rho.y) / eta);
  vec2 major = rho.x >= rho.y ? ddx : ddy;
  vec4 sum = vec4(0.0);
  for (int i = 0; i < n; ++i) {
    float k = (float(i) + 0.5) / float(n) - 0.5;
    sum += textureLod(t, uv + k * major, lodBase);
  }
  return sum / float(n);
}

// Heckbert's EWA (1989, 3.5.8) with a Gaussian, on the level nearest to the minor axis' LOD.
vec4 mfEwa(sampler2D t, TexState s, vec2 uv, vec2 ddx, vec2 ddy) {
  vec2 rho = mfRho(t, ddx, ddy);
  float eta = mfEta(rho, s.maxAniso);
  float lambda = mfBiasClamp(s, log2(max(rho.x, rho.y) / eta));
  int q = textureQueryLevels(t) - 1;
  int level = lambda <= 0.5 ? 0 : min(int(ceil(lambda + 0.5)) - 1, q);
  ivec2 sz = mfLevelSize(t, level);
  float w = float(sz.x), h = float(sz.y);
  float ux = ddx.x * w, vx = ddx.y * h, uy = ddy.x * w, vy = ddy.y * h;
  float rx = sqrt(ux * ux + vx * vx), ry = sqrt(uy * uy + vy * vy);
  if (rx < ry && rx > 0.0 && ry / rx > eta) {
    ux *= ry / (eta * rx);
    vx *= ry / (eta * rx);
  } else if (ry < rx && ry > 0.0 && rx / ry > eta) {
    uy *= rx / (eta * ry);
    vy *= rx / (eta * ry);
  }
  float A = vx * vx + vy * vy + 1.0;
  float B = -2.0 * (ux * vx + uy * vy);
  float C = ux * ux + uy * uy + 1.0;
  float F = A * C - 0.25 * B * B;
  float cu = uv.x * w - 0.5, cv = uv.y * h - 0.5;
  if (isinf(cu) || isnan(cu) || isinf(cv) || isnan(cv) || !(F > 0.0))
    return mfTexel(t, s, level, sz, 0, 0);
  float eu = min(sqrt(C), 64.0), ev = min(sqrt(A), 64.0);
  int i0 = int(ceil(cu - eu)), i1 = int(floor(cu + eu));
  int j0 = int(ceil(cv - ev)), j1 = int(floor(cv + ev));
  vec4 sum = vec4(0.0);
  float wsum = 0.0;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      float du = float(i) - cu, dv = float(j) - cv;
      float qv = A * du * du + B * du * dv + C * dv * dv;
      if (qv >= F) continue;
      float wt = exp(-2.0 * qv / F);
      sum += wt * mfTexel(t, s, level, sz, i, j);
      wsum += wt;
    }
  return wsum > 0.0 ? sum / wsum
                    : mfTexel(t, s, level, sz, mfFloorInt(cu + 0.5), mfFloorInt(cv + 0.5));
}

vec4 mfFilter(sampler2D t, uint which, TexState s, vec2 uv, vec2 ddx, vec2 ddy) {
  if (which == MOIRE_FILTER_ANISOTROPIC_LOD) return mfAnisotropicLod(t, s, uv, ddx, ddy);
  if (which == MOIRE_FILTER_NEAREST) return mfNearest(t, s, uv);
  if (which == MOIRE_FILTER_BILINEAR) return mfBilinear(t, s, 0, uv);
  if (which == MOIRE_FILTER_ANISOTROPIC) return mfAnisotropic(t, s, uv, ddx, ddy);
  if (which == MOIRE_FILTER_EWA) return mfEwa(t, s, uv, ddx, ddy);
  return mfTrilinear(t, s, uv, ddx, ddy);
}

// render.texture.debug (ref::debugColor).
vec4 mfPalette(int level) {
  const vec4 c[8] =
      vec4[8](vec4(0.9, 0.1, 0.1, 1.0), vec4(0.95, 0.55, 0.05, 1.0), vec4(0.9, 0.9, 0.1, 1.0),
              vec4(0.1, 0.8, 0.1, 1.0), vec4(0.1, 0.8, 0.8, 1.0), vec4(0.1, 0.2, 0.95, 1.0),
              vec4(0.6, 0.1, 0.9, 1.0), vec4(0.95, 0.95, 0.95, 1.0));
  return c[clamp(level, 0, 7)];
}
vec4 mfHeat(float t) {
  if (!(t >= 0.0)) t = 0.0;
  t = min(t, 1.0) * 4.0;
  const vec3 stops[5] =
      vec3[5](vec3(0, 0, 1), vec3(0, 1, 1), vec3(0, 1, 0), vec3(1, 1, 0), vec3(1, 0, 0));
  int i = min(int(t), 3);
  float f = t - float(i);
  return vec4(stops[i] + f * (stops[i + 1] - stops[i]), 1.0);
}
vec4 mfDebug(sampler2D t, uint d, TexState s, vec2 ddx, vec2 ddy) {
  vec2 rho = mfRho(t, ddx, ddy);
  float mx = max(rho.x, rho.y), mn = min(rho.x, rho.y);
  if (d == MOIRE_DEBUG_MIP_LEVEL) {
    float lambda = mfBiasClamp(s, log2(mx));
    return mfPalette(lambda <= 0.5 ? 0 : int(ceil(lambda + 0.5)) - 1);
  }
  if (d == MOIRE_DEBUG_ANISOTROPY) return mfHeat(mn > 0.0 ? log2(mx / mn) / 4.0 : 1.0);
  return mfHeat((log2(mx) + 4.0) / 8.0);
}

#endif
