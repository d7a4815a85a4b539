/**
 * @file zooPNGDecode.h
 * @brief Decodes a PNG file held in memory with libpng, every libpng error an error message.
 *
 * VTK 9.1's vtkPNGReader crashes on a truncated or corrupt PNG: after libpng's longjmp it frees
 * pointers the jump left undefined. Here each step that can fail runs in a function of its own
 * that holds nothing but the setjmp, so that a longjmp lands where no local has changed since.
 * The image comes out as vtkPNGReader gives it: palettes expanded to RGB, grey below 8 bits
 * widened, tRNS turned into alpha, 16-bit samples in the machine's byte order, rows bottom-up.
 *
 * Private header of ZooVolume::Filters (not installed).
 */
#ifndef zooPNGDecode_h
#define zooPNGDecode_h

#include "vtk_png.h" // For libpng

#include <csetjmp>
#include <cstring>
#include <string>
#include <vector>

namespace zoo
{
struct PNGImage
{
  int Width = 0;
  int Height = 0;
  int Channels = 0; // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  int BitDepth = 0; // 8 or 16
  std::vector<unsigned char> Pixels; // rows bottom-up (VTK's order), channels interleaved
};

namespace png_detail
{
struct Source
{
  const unsigned char* Data;
  std::size_t Size;
  std::size_t Position;
  char Message[256];
};

extern "C" inline void OnError(png_structp png, png_const_charp message)
{
  auto* source = static_cast<Source*>(png_get_error_ptr(png));
  std::strncpy(source->Message, message ? message : "libpng error", sizeof(source->Message) - 1);
  source->Message[sizeof(source->Message) - 1] = '\0';
  png_longjmp(png, 1);
}

extern "C" inline void OnWarning(png_structp, png_const_charp)
{
}

extern "C" inline void OnRead(png_structp png, png_bytep out, png_size_t length)
{
  auto* source = static_cast<Source*>(png_get_io_ptr(png));
  if (length > source->Size - source->Position)
  {
    png_error(png, "the file ends early (truncated)");
  }
  std::memcpy(out, source->Data + source->Position, length);
  source->Position += length;
}

// png_read_info and the transformations; false after a libpng error.
inline bool ReadHeader(png_structp png, png_infop info)
{
  if (setjmp(png_jmpbuf(png)))
  {
    return false;
  }
  png_read_info(png, info);
  const png_byte colorType = png_get_color_type(png, info);
  const png_byte depth = png_get_bit_depth(png, info);
  if (colorType == PNG_COLOR_TYPE_PALETTE)
  {
    png_set_palette_to_rgb(png);
  }
  if (colorType == PNG_COLOR_TYPE_GRAY && depth < 8)
  {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  if (png_get_valid(png, info, PNG_INFO_tRNS))
  {
    png_set_tRNS_to_alpha(png);
  }
  if (depth > 8)
  {
    const unsigned short one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    if (first == 1)
    {
      png_set_swap(png); // PNG is big-endian; this machine is not
    }
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return true;
}

// png_read_image into `rows` and png_read_end; false after a libpng error.
inline bool ReadRows(png_structp png, png_bytepp rows)
{
  if (setjmp(png_jmpbuf(png)))
  {
    return false;
  }
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}
}

// Decodes `bytes`; false with `why` (one line) when they are not a complete, valid PNG of at
// most 2^28 pixels.
inline bool DecodePNG(const std::string& bytes, PNGImage& image, std::string& why)
{
  image = PNGImage();
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8))
  {
    why = "not a PNG file";
    return false;
  }
  png_detail::Source source{ reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), 0,
    { 0 } };
  png_structp png = png_create_read_struct(
    PNG_LIBPNG_VER_STRING, &source, png_detail::OnError, png_detail::OnWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info)
  {
    png_destroy_read_struct(png ? &png : nullptr, nullptr, nullptr);
    why = "out of memory";
    return false;
  }
  png_set_read_fn(png, &source, png_detail::OnRead);
  png_set_user_limits(png, 1u << 20, 1u << 20);
  bool ok = png_detail::ReadHeader(png, info);
  if (ok)
  {
    const png_uint_32 width = png_get_image_width(png, info);
    const png_uint_32 height = png_get_image_height(png, info);
    const std::size_t rowBytes = png_get_rowbytes(png, info);
    if (static_cast<unsigned long long>(width) * height > (1ULL << 28))
    {
      std::strcpy(source.Message, "more than 2^28 pixels");
      ok = false;
    }
    else
    {
      image.Width = static_cast<int>(width);
      image.Height = static_cast<int>(height);
      image.Channels = png_get_channels(png, info);
      image.BitDepth = png_get_bit_depth(png, info);
      std::vector<unsigned char> topDown(rowBytes * height);
      std::vector<png_bytep> rows(height);
      for (png_uint_32 y = 0; y < height; ++y)
      {
        rows[y] = topDown.data() + rowBytes * y;
      }
      ok = png_detail::ReadRows(png, rows.data());
      if (ok)
      {
        image.Pixels.resize(topDown.size());
        for (png_uint_32 y = 0; y < height; ++y)
        {
          std::memcpy(image.Pixels.data() + rowBytes * (height - 1 - y), rows[y], rowBytes);
        }
      }
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok)
  {
    why = std::string("not a valid PNG: ") + source.Message;
    image = PNGImage();
  }
  return ok;
}
}

#endif
