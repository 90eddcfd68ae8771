#include "swarm/recording/compression.hpp"

#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>

namespace swarm::recording {

std::string_view compression_name(Compression c) {
  switch (c) {
    case Compression::none: return "";
    case Compression::zstd: return "zstd";
    case Compression::lz4: return "lz4";
  }
  return "";
}

std::optional<Compression> compression_from_name(std::string_view name) {
  if (name.empty()) return Compression::none;
  if (name == "zstd") return Compression::zstd;
  if (name == "lz4") return Compression::lz4;
  return std::nullopt;
}

std::string compress(Compression c, std::string_view in) {
  std::string out;
  switch (c) {
    case Compression::none: return std::string(in);
    case Compression::zstd: {
      out.resize(ZSTD_compressBound(in.size()));
      const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 1);
      if (ZSTD_isError(n)) throw std::runtime_error(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
      out.resize(n);
      return out;
    }
    case Compression::lz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = in.size();
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) throw std::runtime_error(fmt::format("lz4: {}", LZ4F_getErrorName(n)));
      out.resize(n);
      return out;
    }
  }
  return out;
}

namespace {

// The output grows with what actually decompresses (from a guess, doubling, never past `size`): a
// header that declares more than its frame holds costs no more than the frame.
std::size_t first_guess(std::size_t in, std::uint64_t size) {
  return static_cast<std::size_t>(std::min<std::uint64_t>(size, std::max<std::uint64_t>(1u << 20, 16ull * in)));
}

}  // namespace

std::string decompress(Compression c, std::span<const std::uint8_t> in, std::uint64_t size) {
  // The declared size comes from the file: checked against the frame and a bound before anything
  // is allocated, so that a damaged header cannot ask for gigabytes.
  if (size > kMaxChunkBytes) throw std::runtime_error(fmt::format("a chunk of {} bytes declared, more than the {} this reader takes", size, kMaxChunkBytes));
  std::string out;
  switch (c) {
    case Compression::none:
      if (in.size() != size) throw std::runtime_error(fmt::format("{} bytes where {} were declared", in.size(), size));
      out.assign(reinterpret_cast<const char*>(in.data()), in.size());
      return out;
    case Compression::zstd: {
      const unsigned long long framed = ZSTD_getFrameContentSize(in.data(), in.size());
      if (framed == ZSTD_CONTENTSIZE_ERROR) throw std::runtime_error("zstd: not a zstd frame");
      if (framed != ZSTD_CONTENTSIZE_UNKNOWN && framed != size)
        throw std::runtime_error(fmt::format("zstd: the frame holds {} bytes where {} were declared", framed, size));
      ZSTD_DCtx* ctx = ZSTD_createDCtx();
      if (!ctx) throw std::runtime_error("zstd: no decompression context");
      out.resize(first_guess(in.size(), size));
      ZSTD_inBuffer src{in.data(), in.size(), 0};
      ZSTD_outBuffer dst{out.data(), out.size(), 0};
      std::size_t rc = 1;
      while (rc != 0) {
        if (dst.pos == dst.size && out.size() < size) {  // room for more, up to the declared size
          out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(size, 2ull * out.size())));
          dst.dst = out.data();
          dst.size = out.size();
        }
        const std::size_t in_before = src.pos, out_before = dst.pos;
        rc = ZSTD_decompressStream(ctx, &dst, &src);
        if (ZSTD_isError(rc)) {
          ZSTD_freeDCtx(ctx);
          throw std::runtime_error(fmt::format("zstd: {}", ZSTD_getErrorName(rc)));
        }
        if (rc != 0 && src.pos == in_before && dst.pos == out_before) break;  // no progress: cut, or more than declared
      }
      ZSTD_freeDCtx(ctx);
      if (rc != 0 || dst.pos != size) throw std::runtime_error(fmt::format("zstd: {} bytes where {} were declared{}", dst.pos, size, rc != 0 ? " (the frame is cut or longer)" : ""));
      out.resize(dst.pos);
      return out;
    }
    case Compression::lz4: {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw std::runtime_error("lz4: no decompression context");
      out.resize(first_guess(in.size(), size));
      std::size_t done_in = 0, done_out = 0, hint = 1;
      while (hint != 0) {
        if (done_out == out.size() && out.size() < size) out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(size, 2ull * out.size())));
        std::size_t src = in.size() - done_in, dst = out.size() - done_out;
        hint = LZ4F_decompress(ctx, out.data() + done_out, &dst, in.data() + done_in, &src, nullptr);
        if (LZ4F_isError(hint)) {
          LZ4F_freeDecompressionContext(ctx);
          throw std::runtime_error(fmt::format("lz4: {}", LZ4F_getErrorName(hint)));
        }
        done_in += src;
        done_out += dst;
        if (hint != 0 && src == 0 && dst == 0) break;  // no progress: cut, or more than declared
      }
      LZ4F_freeDecompressionContext(ctx);
      if (hint != 0 || done_out != size) throw std::runtime_error(fmt::format("lz4: {} bytes where {} were declared", done_out, size));
      out.resize(done_out);
      return out;
    }
  }
  return out;
}

}  // namespace swarm::recording
