#!/usr/bin/env python3
"""Generates tests/data/bad/: the malformed-input corpus (docs/TESTING.md) and its manifest.

Every input is made here, byte by byte, so the corpus carries no third-party data and each case
says exactly what is wrong with it. For each case the manifest gives the command to run (`moire`
arguments, run in a scratch copy of the case's folder), extra environment, symbolic links and
shader edits the runner makes first, and the text the one `moire: error:` line must contain:
the file and the field or offset, written here by hand, never taken from moire's output.

tests/reliability/run_corpus.py runs every case through the binary (a ctest, also under the
ASan/UBSan preset). `tools/make_bad_corpus.py --check` regenerates into a temporary folder and
fails when the committed corpus differs (a ctest runs it, like tools/make_scenes.py --check).

Standard library only.
"""
import argparse
import base64
import filecmp
import json
import os
import shutil
import struct
import sys
import tempfile
import zlib

# --------------------------------------------------------------------------------------------
# Building blocks.


def png_chunk(tag, data):
    c = struct.pack(">I", len(data)) + tag + data
    return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)


def png(width, height, rows=None, ihdr_override=None):
    """An RGBA8 PNG (ISO/IEC 15948: IHDR, IDAT, IEND). `rows`: raw scanlines (filter byte
    included); default: grey pixels for the declared size (only sensible for small sizes)."""
    if rows is None:
        rows = b"".join(b"\x00" + b"\x80\x80\x80\xff" * width for _ in range(height))
    ihdr = ihdr_override or struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", ihdr) +
            png_chunk(b"IDAT", zlib.compress(rows, 9)) + png_chunk(b"IEND", b""))


GOOD_PNG = png(2, 2)

# A JPEG cut after its frame header (ITU T.81 B.2): SOI, APP0 (JFIF), SOF0 for 8x8 with one
# component, then nothing: no DHT, no SOS, no EOI.
JPEG_TRUNCATED = (b"\xff\xd8" + b"\xff\xe0" + struct.pack(">H", 16) + b"JFIF\x00\x01\x01\x00" +
                  struct.pack(">HH", 1, 1) + b"\x00\x00" + b"\xff\xc0" +
                  struct.pack(">HBHHB", 11, 8, 8, 8, 1) + b"\x01\x11\x00")

# An OpenEXR file cut inside its header (OpenEXR file layout: magic 20000630, version 2, then
# attributes name\0type\0size value); the "channels" attribute claims 37 bytes, 4 follow.
EXR_TRUNCATED = (struct.pack("<ii", 20000630, 2) + b"channels\x00chlist\x00" +
                 struct.pack("<i", 37) + b"R\x00\x00\x00")

# Radiance HDR (RGBE): header, resolution line for 4x4, then 5 bytes of a 64-byte raster.
HDR_TRUNCATED = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 4\n" + b"\x80\x80\x80\x81\x80"
HDR_HUGE = (b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 65536 +X 65536\n" +
            b"\x80\x80\x80\x81" * 16)


def f32(*vals):
    return struct.pack("<%df" % len(vals), *vals)


TRI_POS = f32(0, 0, 0, 1, 0, 0, 0, 1, 0)  # 36 bytes
TRI_UV = f32(0, 0, 1, 0, 0, 1)  # 24 bytes


def data_uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(b).decode()


def tri_doc(positions=TRI_POS, textured=False, image_uri="tex.png"):
    """The one-triangle glTF every glTF case starts from, as a dict to be broken."""
    buf = positions + TRI_UV
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(positions)},
            {"buffer": 0, "byteOffset": len(positions), "byteLength": 24},
        ],
        "buffers": [{"byteLength": len(buf), "uri": data_uri(buf)}],
    }
    if textured:
        doc["meshes"][0]["primitives"][0]["material"] = 0
        doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
        doc["textures"] = [{"source": 0}]
        doc["images"] = [{"uri": image_uri}]
    return doc


def js(doc):
    return (json.dumps(doc, indent=1, sort_keys=True) + "\n").encode()


def glb(json_bytes, bin_bytes=None, json_len=None, bin_len=None, total=None):
    """A GLB container (glTF 2.0 spec 4.4): header, JSON chunk, optional BIN chunk; the lengths
    can be overridden to lie."""
    jb = json_bytes + b" " * (-len(json_bytes) % 4)
    body = struct.pack("<II", len(jb) if json_len is None else json_len, 0x4E4F534A) + jb
    if bin_bytes is not None:
        bb = bin_bytes + b"\x00" * (-len(bin_bytes) % 4)
        body += struct.pack("<II", len(bb) if bin_len is None else bin_len, 0x004E4942) + bb
    length = 12 + len(body) if total is None else total
    return b"glTF" + struct.pack("<II", 2, length) + body


def glb_doc():
    buf = TRI_POS + TRI_UV
    doc = tri_doc()
    doc["buffers"] = [{"byteLength": len(buf)}]
    return json.dumps(doc, sort_keys=True).encode(), buf


# --------------------------------------------------------------------------------------------
# The cases. Each: name, category, files {path: bytes}, args, expect [substrings of the error
# line], optional env, symlinks {link: target}, shader_edits, note (what is wrong).

CASES = []


def case(name, category, files, args, expect, note, env=None, symlinks=None, shader_edits=None):
    CASES.append({"name": name, "category": category, "files": files, "args": args,
                  "expect": expect, "note": note, "env": env or {}, "symlinks": symlinks or {},
                  "shader_edits": shader_edits or []})


def render(inp, *extra):
    return ["render", inp, "-o", "out.png", *extra]


def gltf_case(name, doc_or_bytes, expect, note, extra_files=None, args_extra=(), **kw):
    data = doc_or_bytes if isinstance(doc_or_bytes, bytes) else js(doc_or_bytes)
    files = {"m/tri.gltf": data}
    files.update(extra_files or {})
    case(name, "gltf", files, render("m/tri.gltf", *args_extra), ["m/tri.gltf"] + expect, note,
         **kw)


def edited(fn, **kw):
    d = tri_doc(**kw)
    fn(d)
    return d


def build_cases():
    good = js(tri_doc())
    # --- glTF: JSON ---------------------------------------------------------------------------
    gltf_case("gltf_truncated_json", good[: len(good) // 2], ["byte"],
              "the JSON stops half-way; the message gives the byte offset")
    gltf_case("gltf_empty_file", b"", ["byte"], "zero bytes")
    gltf_case("gltf_top_level_array", b"[1, 2, 3]\n", ["object"], "the document is not an object")
    gltf_case("gltf_no_asset", edited(lambda d: d.pop("asset")), ["asset"],
              "3.2: asset is required")
    # --- glTF: accessors ----------------------------------------------------------------------
    gltf_case("gltf_component_type_unknown",
              edited(lambda d: d["accessors"][0].update(componentType=5127)),
              ["accessors[0]", "componentType"], "5127 is no glTF component type")
    gltf_case("gltf_position_unsigned_short",
              edited(lambda d: d["accessors"][0].update(componentType=5123)),
              ["attributes.POSITION", "componentType"],
              "3.7.2.1: POSITION is float (quantized positions need KHR_mesh_quantization)")
    gltf_case("gltf_texcoord_signed_byte",
              edited(lambda d: d["accessors"][1].update(componentType=5120, normalized=True)),
              ["attributes.TEXCOORD_0", "componentType"],
              "3.7.2.1: TEXCOORD is float, or normalized unsigned byte/short")
    gltf_case("gltf_position_type_vec2",
              edited(lambda d: d["accessors"][0].update(type="VEC2")),
              ["attributes.POSITION", "type"], "POSITION must be VEC3")
    gltf_case("gltf_indices_float",
              edited(lambda d: (d["meshes"][0]["primitives"][0].update(indices=1))),
              ["indices", "unsigned"], "indices point at a float accessor")
    idx_buf = TRI_POS + TRI_UV + struct.pack("<HHH", 0, 1, 7) + b"\0\0"

    def bad_index(d):
        d["buffers"][0] = {"byteLength": len(idx_buf), "uri": data_uri(idx_buf)}
        d["bufferViews"].append({"buffer": 0, "byteOffset": 60, "byteLength": 6})
        d["accessors"].append({"bufferView": 2, "componentType": 5123, "count": 3,
                               "type": "SCALAR"})
        d["meshes"][0]["primitives"][0]["indices"] = 2

    gltf_case("gltf_index_out_of_range", edited(bad_index), ["indices", "index 7"],
              "index 7 in a 3-vertex primitive")
    gltf_case("gltf_accessor_index_missing",
              edited(lambda d: d["meshes"][0]["primitives"][0]["attributes"].update(POSITION=42)),
              ["POSITION", "42"], "the attribute names accessor 42 of 2")
    gltf_case("gltf_bufferview_index_missing",
              edited(lambda d: d["accessors"][0].update(bufferView=9)),
              ["accessors[0]", "bufferView"], "bufferView 9 of 2")
    gltf_case("gltf_buffer_index_missing",
              edited(lambda d: d["bufferViews"][0].update(buffer=5)),
              ["bufferViews[0].buffer"], "buffer 5 of 1")
    # --- glTF: ranges -------------------------------------------------------------------------
    gltf_case("gltf_bufferview_length_beyond_buffer",
              edited(lambda d: d["bufferViews"][1].update(byteLength=4096)),
              ["bufferViews[1]", "byteLength"], "the view runs 4036 bytes past the buffer")
    gltf_case("gltf_bufferview_offset_beyond_buffer",
              edited(lambda d: d["bufferViews"][1].update(byteOffset=1000)),
              ["bufferViews[1]", "1000"], "the view starts past the buffer")
    gltf_case("gltf_accessor_count_beyond_view",
              edited(lambda d: d["accessors"][0].update(count=10)),
              ["POSITION", "bufferViews[0]"], "10 VEC3 floats in a 36-byte view")
    gltf_case("gltf_accessor_offset_beyond_view",
              edited(lambda d: d["accessors"][1].update(byteOffset=100)),
              ["TEXCOORD_0", "offset 100"], "the accessor starts past its view")
    gltf_case("gltf_stride_smaller_than_element",
              edited(lambda d: d["bufferViews"][0].update(byteStride=4)),
              ["POSITION", "byteStride"], "a 12-byte element with a 4-byte stride")
    gltf_case("gltf_count_wraps_32bit",
              edited(lambda d: d["accessors"][0].update(count=0x15555556)),
              ["POSITION", "357913942"],
              "count * 12 bytes = 2^32 + 8 wraps a 32-bit size to 8 bytes, which would fit")
    gltf_case("gltf_count_overflows_64bit",
              edited(lambda d: d["accessors"][0].update(count=0x1555555555555556)),
              ["POSITION"], "count * 12 overflows even a 64-bit size")
    gltf_case("gltf_buffer_bytelength_huge",
              edited(lambda d: d["buffers"][0].update(byteLength=1 << 40)),
              ["buffers[0].byteLength", "--max-buffer-bytes"],
              "a 1 TiB buffer: refused by the buffer limit before anything is read")
    gltf_case("gltf_buffer_over_user_limit", tri_doc(),
              ["buffers[0].byteLength", "--max-buffer-bytes"],
              "a 60-byte buffer with --max-buffer-bytes 32", args_extra=("--max-buffer-bytes", "32"))
    gltf_case("gltf_sparse_indices_out_of_range",
              edited(lambda d: d["accessors"].append(
                  {"componentType": 5126, "count": 3, "type": "VEC3",
                   "sparse": {"count": 1, "indices": {"bufferView": 0, "byteOffset": 12,
                                                      "componentType": 5125},
                              "values": {"bufferView": 0}}})
                     or d["meshes"][0]["primitives"][0]["attributes"].update(POSITION=2)),
              ["POSITION", "sparse.indices"], "the sparse index is the bits of 1.0f, past count 3")
    # --- glTF: values -------------------------------------------------------------------------
    nan = float("nan")
    inf = float("inf")
    gltf_case("gltf_nan_position", tri_doc(positions=f32(0, 0, 0, 1, nan, 0, 0, 1, 0)),
              ["POSITION", "vertex 1", "NaN"], "vertex 1's y is NaN")
    gltf_case("gltf_inf_position", tri_doc(positions=f32(0, 0, 0, 1, 0, 0, 0, inf, 0)),
              ["POSITION", "vertex 2", "Inf"], "vertex 2's y is +Inf")
    gltf_case("gltf_node_matrix_nan",
              edited(lambda d: d["nodes"][0].update(matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
                                                            0, 0, 0, 1e39])),
              ["nodes[0]", "non-finite"], "1e39 is Inf as a float")
    gltf_case("gltf_node_cycle", edited(lambda d: d["nodes"].extend(
        [{"children": [2]}, {"children": [1]}])), ["nodes[1]", "cycle"],
        "3.5.3: nodes 1 and 2 are each other's child")
    gltf_case("gltf_texture_image_missing", edited(lambda d: d["textures"].__setitem__(
        0, {"source": 3}), textured=True), ["textures[0].source"], "image 3 of 1",
        extra_files={"m/tex.png": GOOD_PNG})
    # --- glTF: files and URIs -----------------------------------------------------------------
    gltf_case("gltf_buffer_file_missing",
              edited(lambda d: d["buffers"][0].update(uri="missing.bin")),
              ["buffers[0].uri", "missing.bin"], "the .bin does not exist")
    gltf_case("gltf_image_file_missing", tri_doc(textured=True, image_uri="missing.png"),
              ["images[0].uri", "missing.png"], "the texture does not exist")
    secret = {"secret.bin": TRI_POS + TRI_UV}
    gltf_case("gltf_uri_dotdot", edited(lambda d: d["buffers"][0].update(uri="../secret.bin")),
              ["buffers[0].uri", "outside"], "'..' leaves the glTF's folder", extra_files=secret)
    gltf_case("gltf_uri_percent_dotdot",
              edited(lambda d: d["buffers"][0].update(uri="%2E%2E/secret.bin")),
              ["buffers[0].uri", "outside"], "'..' percent-encoded", extra_files=secret)
    gltf_case("gltf_uri_absolute",
              edited(lambda d: d["buffers"][0].update(uri="/etc/passwd")),
              ["buffers[0].uri", "absolute"], "an absolute path")
    gltf_case("gltf_uri_scheme_file",
              edited(lambda d: d["buffers"][0].update(uri="file:///etc/passwd")),
              ["buffers[0].uri", "scheme"], "a file: URL")
    gltf_case("gltf_image_uri_dotdot", tri_doc(textured=True, image_uri="../secret.png"),
              ["images[0].uri", "outside"], "a texture outside the folder",
              extra_files={"secret.png": GOOD_PNG})
    gltf_case("gltf_uri_symlink_out", edited(lambda d: d["buffers"][0].update(uri="link.bin")),
              ["buffers[0].uri", "outside"], "a symbolic link inside the folder points out",
              extra_files=secret, symlinks={"m/link.bin": "../secret.bin"})
    gltf_case("gltf_uri_tilde_not_expanded",
              edited(lambda d: d["buffers"][0].update(uri="~/secret.bin")),
              ["buffers[0].uri", "~/secret.bin"], "'~' is a folder name, never the home folder")
    gltf_case("gltf_base64_invalid",
              edited(lambda d: d["buffers"][0].update(
                  uri="data:application/octet-stream;base64,!!not*base64??")),
              ["buffers[0]", "base64"], "characters outside the base64 alphabet")
    gltf_case("gltf_base64_short",
              edited(lambda d: d["buffers"][0].update(uri=data_uri(TRI_POS))),
              ["buffers[0]", "byteLength"], "36 decoded bytes for a 60-byte buffer")
    gltf_case("gltf_image_base64_invalid",
              tri_doc(textured=True, image_uri="data:image/png;base64,%%%%"),
              ["images[0]"], "an image data URI that is not base64")
    gltf_case("gltf_image_not_an_image", tri_doc(textured=True),
              ["images[0]", "tex.png"], "tex.png holds text", extra_files={"m/tex.png": b"hello"})
    gltf_case("gltf_image_truncated_png", tri_doc(textured=True),
              ["images[0]", "tex.png"], "the texture's PNG stops inside IDAT",
              extra_files={"m/tex.png": png(16, 16)[:60]})
    gltf_case("gltf_image_huge_header", tri_doc(textured=True),
              ["images[0]", "65536", "--max-image-size"],
              "the texture's IHDR claims 65536 x 65536 (16 GiB as RGBA8)",
              extra_files={"m/tex.png": png(65536, 65536, rows=b"\x00" * 64)})
    gltf_case("gltf_image_over_user_limit", tri_doc(textured=True),
              ["images[0]", "--max-image-size"], "a 16x16 texture with --max-image-size 8",
              extra_files={"m/tex.png": png(16, 16)}, args_extra=("--max-image-size", "8", "--size", "8x8"))
    gltf_case("gltf_asset_memory_over_limit", tri_doc(textured=True),
              ["--max-asset-memory"], "a 64x64 texture (16 KiB) with --max-asset-memory 4096",
              extra_files={"m/tex.png": png(64, 64)}, args_extra=("--max-asset-memory", "4096"))
    # --- GLB ----------------------------------------------------------------------------------
    jb, bb = glb_doc()

    def glb_case(name, data, expect, note):
        case(name, "glb", {"m/tri.glb": data}, render("m/tri.glb"), ["m/tri.glb"] + expect, note)

    glb_case("glb_json_chunk_length_too_long", glb(jb, bb, json_len=len(jb) + 4096),
             ["chunk"], "the JSON chunk claims 4 KiB more than the file holds")
    glb_case("glb_bin_chunk_length_too_long", glb(jb, bb, bin_len=1 << 20), ["chunk"],
             "the BIN chunk claims 1 MiB")
    glb_case("glb_json_chunk_length_zero", glb(jb, bb, json_len=0), ["chunk"],
             "a JSON chunk of length 0")
    glb_case("glb_total_length_wrong", glb(jb, bb, total=12), ["length"],
             "the header's length says 12 bytes")
    glb_case("glb_truncated_header", b"glTF\x02\x00\x00\x00", ["GLB"], "8 bytes")
    glb_case("glb_bad_magic", b"glTX" + glb(jb, bb)[4:], ["glTF"], "the magic is 'glTX'")
    glb_case("glb_json_chunk_odd_length", glb(jb, bb, json_len=len(jb) - 1), ["chunk"],
             "4.4.3: chunk lengths are multiples of 4")
    # --- images (through `moire compare`, which reads any image) -------------------------------
    def image_case(name, fname, data, expect, note, args_extra=()):
        case(name, "image", {fname: data, "good.png": GOOD_PNG},
             ["compare", fname, "good.png", *args_extra], [fname] + expect, note)

    image_case("png_truncated", "bad.png", png(16, 16)[:60], ["decode"],
               "the PNG stops inside IDAT")
    image_case("png_signature_only", "bad.png", b"\x89PNG\r\n\x1a\n", [],
               "the 8-byte signature and nothing else")
    image_case("png_zero_width", "bad.png",
               png(0, 4, rows=b"\x00" * 4,
                   ihdr_override=struct.pack(">IIBBBBB", 0, 4, 8, 6, 0, 0, 0)), [],
               "IHDR width 0")
    image_case("png_zero_height", "bad.png",
               png(4, 0, rows=b"", ihdr_override=struct.pack(">IIBBBBB", 4, 0, 8, 6, 0, 0, 0)), [],
               "IHDR height 0")
    image_case("png_huge_header", "bad.png", png(65536, 65536, rows=b"\x00" * 64),
               ["65536", "--max-image-size"], "IHDR claims 65536 x 65536")
    image_case("png_bad_crc", "bad.png", GOOD_PNG[:29] + b"\0\0\0\0" + GOOD_PNG[33:], [],
               "IHDR's CRC is zero")
    image_case("png_not_an_image", "bad.png", b"just some text\n", [], "text named .png")
    image_case("jpeg_truncated", "bad.jpg", JPEG_TRUNCATED, [], "a JPEG cut after SOF0")
    image_case("exr_truncated", "bad.exr", EXR_TRUNCATED, [], "an EXR cut inside its header")
    image_case("hdr_truncated", "bad.hdr", HDR_TRUNCATED, [], "an HDR cut inside its raster")
    image_case("hdr_huge_header", "bad.hdr", HDR_HUGE, ["65536", "--max-image-size"],
               "the resolution line claims 65536 x 65536")
    image_case("image_empty_file", "bad.png", b"", [], "zero bytes")
    # --- scene files --------------------------------------------------------------------------
    tri = {"m/tri.gltf": good}

    def scene_case(name, text, expect, note, args_extra=()):
        files = dict(tri)
        files["s.json"] = text if isinstance(text, bytes) else (json.dumps(text) + "\n").encode()
        case(name, "scene", files, render("s.json", *args_extra), ["s.json"] + expect, note)

    scene_case("scene_truncated_json", b'{"gltf": "m/tri.gltf", "image": {"width": 6',
               ["byte"], "the JSON stops inside image")
    scene_case("scene_not_an_object", b"[]\n", ["object"], "a top-level array")
    scene_case("scene_wrong_type_width", {"gltf": "m/tri.gltf", "image": {"width": "800"}},
               ["image.width"], "a string where an integer belongs")
    scene_case("scene_wrong_type_gltf", {"gltf": 5}, ["gltf"], "a number where a path belongs")
    scene_case("scene_wrong_type_bool", {"gltf": "m/tri.gltf", "light": {"enabled": "yes"}},
               ["light.enabled"], "a string where a boolean belongs")
    scene_case("scene_unknown_field", {"gltf": "m/tri.gltf", "camra": {}}, ["camra"],
               "a misspelt section")
    scene_case("scene_unknown_nested_field", {"gltf": "m/tri.gltf", "image": {"widht": 5}},
               ["image.widht"], "a misspelt field")
    scene_case("scene_negative_width", {"gltf": "m/tri.gltf", "image": {"width": -5}},
               ["image.width"], "a negative size")
    scene_case("scene_zero_height", {"gltf": "m/tri.gltf", "image": {"height": 0}},
               ["image.height"], "a zero size")
    scene_case("scene_width_beyond_device", {"gltf": "m/tri.gltf", "image": {"width": 16385}},
               ["image.width", "16384"], "one more than lavapipe's maxImageDimension2D")
    scene_case("scene_fsaa_beyond_device",
               {"gltf": "m/tri.gltf", "image": {"width": 9000, "height": 8},
                "render": {"aa": {"method": "fsaa", "fsaa_factor": 2}}},
               ["render.aa", "maxImageDimension2D"],
               "9000 x 2 = 18000 > 16384 for the supersampled image")
    scene_case("scene_msaa_8_on_lavapipe",
               {"gltf": "m/tri.gltf", "image": {"width": 8, "height": 8},
                "render": {"aa": {"samples": 8}}},
               ["render.aa.samples", "1, 4"], "lavapipe does 1x and 4x only")
    scene_case("scene_samples_not_power_of_two", {"gltf": "m/tri.gltf",
                                                  "render": {"aa": {"samples": 3}}},
               ["render.aa.samples"], "3 samples")
    scene_case("scene_gltf_missing", {"gltf": "nope.gltf"}, ["nope.gltf", "not found"],
               "the glTF the scene names does not exist")
    scene_case("scene_gltf_escapes_nothing_expanded", {"gltf": "$HOME/tri.gltf"},
               ["$HOME/tri.gltf", "not found"], "no environment expansion in paths")
    scene_case("scene_nan_via_override", {"gltf": "m/tri.gltf"}, ["camera.fov"],
               "--set camera.fov=500", args_extra=("--set", "camera.fov=500"))
    scene_case("scene_override_unknown", {"gltf": "m/tri.gltf"}, ["no.such.field"],
               "--set of a field that does not exist", args_extra=("--set", "no.such.field=1"))
    scene_case("scene_image_over_user_limit", {"gltf": "m/tri.gltf", "image": {"width": 64,
                                                                              "height": 64}},
               ["image.width", "--max-image-size"], "64 px wide with --max-image-size 32",
               args_extra=("--max-image-size", "32"))
    # --- shaders (a copy of shaders/ with one edit, through MOIRE_SHADER_DIR) ------------------
    def shader_case(name, edits, expect, note):
        case(name, "shader", dict(tri), render("m/tri.gltf", "--size", "8x8"), expect, note,
             env={"MOIRE_SHADER_DIR": "shaders", "XDG_CACHE_HOME": "cache"}, shader_edits=edits)

    shader_case("shader_syntax_error",
                [{"file": "mesh.frag", "before": "void main", "insert": "this is not glsl;\n"}],
                ["mesh.frag:{line}", "'this'"], "a line that is not GLSL")
    shader_case("shader_missing_include",
                [{"file": "mesh.frag", "before": "void main",
                  "insert": "#include \"no_such_file.glsl\"\n"}],
                ["mesh.frag:", "no_such_file.glsl"], "an #include of a file that does not exist")
    shader_case("shader_include_cycle",
                [{"file": "include/cycle_a.glsl", "write": "#include \"cycle_b.glsl\"\n"},
                 {"file": "include/cycle_b.glsl", "write": "#include \"cycle_a.glsl\"\n"},
                 {"file": "mesh.frag", "before": "void main",
                  "insert": "#include \"cycle_a.glsl\"\n"}],
                ["cycle_a.glsl", "cycle"], "a.glsl includes b.glsl includes a.glsl")
    # --- CLI ----------------------------------------------------------------------------------
    def cli_case(name, args, expect, note, files=None):
        case(name, "cli", dict(files if files is not None else tri), args, expect, note)

    cli_case("cli_unknown_flag", render("m/tri.gltf", "--bogus"), ["--bogus"], "no such flag")
    cli_case("cli_missing_output", ["render", "m/tri.gltf"], ["--output"], "no -o")
    cli_case("cli_missing_input", ["render", "-o", "out.png"], ["input"], "no input file")
    cli_case("cli_missing_option_value", ["render", "m/tri.gltf", "-o"], ["-o"],
             "-o without its value")
    cli_case("cli_output_folder_missing", ["render", "m/tri.gltf", "-o", "no/such/dir/out.png"],
             ["no/such/dir", "-o"], "the output's folder does not exist")
    cli_case("cli_output_bad_extension", ["render", "m/tri.gltf", "-o", "out.bmp"],
             ["out.bmp", ".bmp"], "an unsupported output format")
    cli_case("cli_bad_size", render("m/tri.gltf", "--size", "12by4"), ["--size"], "not WxH")
    cli_case("cli_bad_backend", render("m/tri.gltf", "--backend", "metal"), ["metal"],
             "no such backend")
    cli_case("cli_negative_threads", render("m/tri.gltf", "--threads", "-3"),
             ["--threads", "at least 0"],
             "a negative thread count")
    cli_case("cli_unknown_subcommand", ["paint", "m/tri.gltf"], ["paint"], "no such command")
    cli_case("cli_no_subcommand", [], ["command", "render"], "no command at all")
    cli_case("cli_unknown_flag_before_command", ["--bogus", *render("m/tri.gltf")], ["--bogus"],
             "an unknown flag before the command")
    cli_case("cli_input_missing_file", render("nope.gltf"), ["nope.gltf", "not found"],
             "the input does not exist")
    cli_case("cli_input_not_expanded", render("~/tri.gltf"), ["~/tri.gltf", "not found"],
             "'~' is not expanded (no shell anywhere)")
    cli_case("cli_input_shell_metacharacters", render("$(touch PWNED).gltf"),
             ["$(touch PWNED).gltf", "not found"],
             "a file name with shell syntax is only a name: PWNED must not appear")
    cli_case("cli_bad_limit_value", render("m/tri.gltf", "--max-image-size", "0"),
             ["--max-image-size", "range 1"], "a zero limit")
    cli_case("cli_limit_not_a_number", render("m/tri.gltf", "--max-buffer-bytes", "lots"),
             ["--max-buffer-bytes", "lots"], "a limit that is not a number")
    cli_case("cli_bad_timeout", render("m/tri.gltf", "--timeout", "-1"), ["--timeout"],
             "a negative time-out")
    cli_case("cli_compare_missing_file", ["compare", "nope.png", "good.png"],
             ["nope.png", "not found"], "compare with a file that does not exist",
             files={"good.png": GOOD_PNG})


# --------------------------------------------------------------------------------------------


def write_corpus(out):
    build_cases()
    names = set()
    manifest = []
    for c in CASES:
        assert c["name"] not in names, c["name"]
        names.add(c["name"])
        for rel, data in c["files"].items():
            p = os.path.join(out, c["name"], rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "wb") as f:
                f.write(data)
        if not c["files"]:
            os.makedirs(os.path.join(out, c["name"]), exist_ok=True)
        entry = {k: c[k] for k in ("name", "category", "note", "args", "expect")}
        for k in ("env", "symlinks", "shader_edits"):
            if c[k]:
                entry[k] = c[k]
        manifest.append(entry)
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump({"generator": "tools/make_bad_corpus.py", "cases": manifest}, f, indent=1)
        f.write("\n")
    return len(manifest)


def same_tree(a, b):
    cmp = filecmp.dircmp(a, b)
    if cmp.left_only or cmp.right_only or cmp.diff_files or cmp.funny_files:
        print("differs:", cmp.left_only, cmp.right_only, cmp.diff_files, file=sys.stderr)
        return False
    for sub in cmp.common_dirs:
        if not same_tree(os.path.join(a, sub), os.path.join(b, sub)):
            return False
    # dircmp compares shallowly (size and mtime); compare bytes.
    for f in cmp.common_files:
        if not filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False):
            print("differs:", os.path.join(b, f), file=sys.stderr)
            return False
    return True


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "tests", "data", "bad"))
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temporary folder and compare with --out")
    a = ap.parse_args()
    if a.check:
        with tempfile.TemporaryDirectory() as tmp:
            n = write_corpus(tmp)
            if not same_tree(tmp, a.out):
                print("tests/data/bad is not what tools/make_bad_corpus.py writes; run it",
                      file=sys.stderr)
                return 1
            print("%d cases match" % n)
            return 0
    if os.path.isdir(a.out):
        shutil.rmtree(a.out)
    os.makedirs(a.out)
    print("%d cases written to %s" % (write_corpus(a.out), a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
