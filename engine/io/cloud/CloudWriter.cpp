#include "io/cloud/CloudWriter.hpp"

#include "io/cloud/internal/Formats.hpp"

namespace traverse {

struct CloudWriter::Impl {
  std::unique_ptr<cloudio::Output> out;
  cloudio::WriterPtr format;
  bool started = false;
  std::uint64_t points = 0;
};

CloudWriter::CloudWriter() = default;
CloudWriter::~CloudWriter() = default;
CloudWriter::CloudWriter(CloudWriter&&) noexcept = default;
CloudWriter& CloudWriter::operator=(CloudWriter&&) noexcept = default;

bool CloudWriter::isOpen() const { return impl_ != nullptr; }
std::uint64_t CloudWriter::pointsWritten() const { return impl_ ? impl_->points : 0; }

Status CloudWriter::open(const std::string& path, std::uint32_t fields,
                         const CloudWriteOptions& options) {
  if (impl_) throw PreconditionError("CloudWriter::open called twice");
  auto impl = std::make_unique<Impl>();
  std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  switch (cloudFormatFromExtension(path)) {
    case CloudFormat::Ply: impl->format = cloudio::makePlyWriter(fields, options); break;
    case CloudFormat::Pcd: impl->format = cloudio::makePcdWriter(fields, options); break;
    case CloudFormat::Las:
      if (ext == ".laz") {
        return Error::unsupported(path + ": this build cannot write LAZ; write .las and " +
                                  "compress it with laszip or pdal");
      }
      impl->format = cloudio::makeLasWriter(fields, options);
      break;
    case CloudFormat::Xyz:
      impl->format = cloudio::makeXyzWriter(fields, ext == ".csv" ? ',' : ' ');
      break;
    default:
      return Error::invalid(path + ": unknown point-cloud extension (use .ply, .pcd, .las, " +
                            ".xyz, .txt or .csv)");
  }
  auto out = cloudio::Output::create(path);
  if (!out.ok()) return out.error();
  impl->out = std::move(out).value();
  impl_ = std::move(impl);
  return {};
}

Status CloudWriter::write(const PointCloud& chunk) {
  if (!impl_) throw PreconditionError("CloudWriter::write before open");
  TRAVERSE_TRY(chunk.validate());
  if (!impl_->started) {
    impl_->started = true;
    TRAVERSE_TRY(impl_->format->begin(*impl_->out, chunk));
  }
  if (chunk.empty()) return {};
  TRAVERSE_TRY(impl_->format->write(*impl_->out, chunk));
  impl_->points += chunk.size();
  return {};
}

Status CloudWriter::close() {
  if (!impl_) throw PreconditionError("CloudWriter::close before open");
  std::unique_ptr<Impl> impl = std::move(impl_);
  if (!impl->started) TRAVERSE_TRY(impl->format->begin(*impl->out, PointCloud{}));
  TRAVERSE_TRY(impl->format->finish(*impl->out, impl->points));
  return impl->out->commit();
}

}  // namespace traverse
