#include "swarm/recording/compression.hpp"

#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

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

std::string decompress(Compression c, std::span<const std::uint8_t> in, std::uint64_t size) {
  std::string out(size, '\0');
  switch (c) {
    case Compression::none:
      if (in.size() != size) throw std::runtime_error(fmt::format("{} bytes where {} were declared", in.size(), size));
      out.assign(reinterpret_cast<const char*>(in.data()), in.size());
      return out;
    case Compression::zstd: {
      const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
      if (ZSTD_isError(n)) throw std::runtime_error(fmt::format("zstd: {}", ZSTD_getErrorName(n)));
      if (n != size) throw std::runtime_error(fmt::format("zstd: {} bytes where {} were declared", n, size));
      return out;
    }
    case Compression::lz4: {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw std::runtime_error("lz4: no decompression context");
      std::size_t done_in = 0, done_out = 0, hint = 1;
      while (hint != 0 && done_in < in.size()) {
        std::size_t src = in.size() - done_in, dst = out.size() - done_out;
        hint = LZ4F_decompress(ctx, out.data() + done_out, &dst, in.data() + done_in, &src, nullptr);
        if (LZ4F_isError(hint)) {
          LZ4F_freeDecompressionContext(ctx);
          throw std::runtime_error(fmt::format("lz4: {}", LZ4F_getErrorName(hint)));
        }
        done_in += src;
        done_out += dst;
        if (src == 0 && dst == 0) break;  // no progress: more output than declared
      }
      LZ4F_freeDecompressionContext(ctx);
      if (hint != 0 || done_out != size) throw std::runtime_error(fmt::format("lz4: {} bytes where {} were declared", done_out, size));
      return out;
    }
  }
  return out;
}

}  // namespace swarm::recording
