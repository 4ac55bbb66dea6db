// Base-colour images: recognised by their first bytes and decoded with
// OpenCV into mesh::Texture's RGBA.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "lavender/mesh/mesh.h"

namespace lavender::mesh {

// The file's signature: PNG's eight bytes or JPEG's FF D8 FF (never the name's extension).
bool is_png_or_jpeg(std::string_view bytes);

// The largest image side a texture may have (a GL texture's side on
// llvmpipe is at most 16384; a leaf needs far less).
inline constexpr int kMaxTextureSide = 8192;

// Decodes a PNG or JPEG image (grey, RGB or RGBA, 8 or 16 bits) into RGBA 8 bits.
// `source` names it in the texture and in the InputError when it cannot be
// decoded or its header says it is wider or taller than kMaxTextureSide
// (checked before decoding, so that no header makes it allocate gigabytes).
Texture decode_texture(std::string_view bytes, const std::string& source);

// The texture with its alpha replaced by `mask`'s: its alpha channel when
// it has one, else its grey value (an OBJ map_d), resized to the texture's size.
Texture with_alpha_from(Texture texture, std::string_view mask, const std::string& mask_source);

}  // namespace lavender::mesh
