#include "slurry/vtk.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace slurry::vtk {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);

namespace {
const char* byte_order() { return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian"; }

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// <DataArray> with base64(UInt64 byte count + values).
template <class T>
void data_array(std::string& out, const char* type, const std::string& name, int components,
                const std::vector<T>& values) {
  std::string bytes;
  const std::uint64_t n = values.size() * sizeof(T);
  bytes.append(reinterpret_cast<const char*>(&n), sizeof n);
  bytes.append(reinterpret_cast<const char*>(values.data()), n);
  out += "        <DataArray type=\"";
  out += type;
  out += "\"";
  if (!name.empty()) out += " Name=\"" + name + "\"";
  out += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"binary\">\n          ";
  out += base64(bytes.data(), bytes.size());
  out += "\n        </DataArray>\n";
}

// 3 components per point; 2D vectors padded with z = 0.
template <int D>
std::vector<double> as_3d(const std::vector<Vec<D>>& v) {
  std::vector<double> out(3 * v.size(), 0.0);
  for (size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < D; ++k) out[3 * i + k] = v[i][k];
  return out;
}

// An UnstructuredGrid of n vertex cells around the given points and point data.
std::string grid(double time, const std::vector<double>& points, const std::string& point_data) {
  const size_t n = points.size() / 3;
  std::string s;
  s.reserve(point_data.size() + points.size() * 12 + 1024);
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"";
  s += byte_order();
  s += "\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n";
  // TimeValue: ParaView shows the simulated time of a lone snapshot too.
  s += "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" +
       number(time) + "</DataArray>\n    </FieldData>\n";
  s += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" + std::to_string(n) + "\">\n";
  s += "      <PointData>\n" + point_data + "      </PointData>\n";
  s += "      <Points>\n";
  data_array(s, "Float64", "Points", 3, points);
  s += "      </Points>\n      <Cells>\n";
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  data_array(s, "Int64", "connectivity", 1, connectivity);
  data_array(s, "Int64", "offsets", 1, offsets);
  data_array(s, "UInt8", "types", 1, types);
  s += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return s;
}

std::string xml_escape(const std::string& in) {
  std::string out;
  for (char c : in) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  auto tmp = path;
  tmp += ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + tmp.string());
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot write " + tmp.string() + " (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}
}  // namespace

std::string base64(const void* data, size_t bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 3 <= bytes; i += 3) {
    const std::uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += digits[(v >> 6) & 63];
    out += digits[v & 63];
  }
  if (const size_t rest = bytes - i; rest > 0) {
    const std::uint32_t v = (p[i] << 16) | (rest == 2 ? p[i + 1] << 8 : 0);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += rest == 2 ? digits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

const std::vector<std::string>& particle_fields() {
  static const std::vector<std::string> names = {"position", "velocity", "density", "pressure", "body_id",
                                                 "shear_rate", "particle_id"};
  return names;
}

template <int D>
std::string unavailable(const Scene<D>& scene, const std::string& field) {
  const auto& names = particle_fields();
  if (std::find(names.begin(), names.end(), field) == names.end()) return "unknown field";
  if (field == "body_id" && scene.body_count() == 0) return "the scene has no bodies";
  if (field == "shear_rate") return shear_rate_unavailable(scene.config().fluid.viscosity_model);
  return "";
}

template <int D>
std::vector<std::string> default_fields(const Scene<D>& scene) {
  std::vector<std::string> f = {"position", "velocity", "density", "pressure"};
  if (scene.body_count() > 0) f.push_back("body_id");
  // The particles are renumbered as the run goes (SceneConfig::renumber_every):
  // the number each was built with follows a particle from snapshot to snapshot.
  if (scene.config().renumber_every > 0) f.push_back("particle_id");
  return f;
}

template <int D>
size_t write_particles(const Scene<D>& scene, const std::filesystem::path& path,
                       const std::vector<std::string>& fields) {
  std::string point_data;
  for (const auto& f : fields) {
    if (const auto why = unavailable(scene, f); !why.empty()) {
      throw std::invalid_argument("snapshot field '" + f + "': " + why);
    }
    if (f == "velocity") data_array(point_data, "Float64", "velocity", 3, as_3d<D>(scene.velocities()));
    if (f == "density") data_array(point_data, "Float64", "density", 1, scene.densities());
    if (f == "pressure") data_array(point_data, "Float64", "pressure", 1, scene.pressures());
    if (f == "body_id") data_array(point_data, "Int32", "body_id", 1, scene.body_of());
    if (f == "shear_rate") data_array(point_data, "Float64", "shear_rate", 1, scene.shear_rates());
    if (f == "particle_id") data_array(point_data, "Int32", "particle_id", 1, scene.particle_ids());
  }
  const std::string text = grid(scene.time(), as_3d<D>(scene.positions()), point_data);
  write_file(path, text);
  return text.size();
}

template <int D>
size_t write_bodies(const Scene<D>& scene, const std::filesystem::path& path) {
  const size_t nb = scene.body_count();
  std::vector<Vec<D>> centres(nb), velocities(nb), axes(nb);
  std::vector<double> omega(3 * nb, 0.0), angle(nb);
  std::vector<std::int32_t> id(nb);
  for (size_t b = 0; b < nb; ++b) {
    const auto& r = scene.body(b);
    centres[b] = r.centre();
    velocities[b] = r.velocity();
    axes[b] = r.axis();
    angle[b] = r.orientation_angle() * 180.0 / std::numbers::pi;
    id[b] = static_cast<std::int32_t>(b);
    const auto w = r.angular_velocity();
    if constexpr (D == 2) {
      omega[3 * b + 2] = w;
    } else {
      for (int k = 0; k < 3; ++k) omega[3 * b + k] = w[k];
    }
  }
  std::string point_data;
  data_array(point_data, "Int32", "body_id", 1, id);
  data_array(point_data, "Float64", "velocity", 3, as_3d<D>(velocities));
  data_array(point_data, "Float64", "angular_velocity", 3, omega);
  data_array(point_data, "Float64", "axis", 3, as_3d<D>(axes));
  data_array(point_data, "Float64", "orientation_angle", 1, angle);
  const std::string text = grid(scene.time(), as_3d<D>(centres), point_data);
  write_file(path, text);
  return text.size();
}

size_t write_image(const SampledGrid& grid, const std::filesystem::path& path) {
  const size_t np = grid.points();
  std::string extent;
  // (appended piecewise: "lit" + std::string trips GCC 12's -Wrestrict false positive)
  for (int a = 0; a < 3; ++a) {
    extent += a ? " 0 " : "0 ";
    extent += std::to_string(grid.n[a] - 1);
  }
  std::string origin, spacing;
  for (int a = 0; a < 3; ++a) {
    if (a) {
      origin += ' ';
      spacing += ' ';
    }
    origin += number(grid.origin[a]);
    spacing += number(grid.spacing[a]);
  }
  std::string point_data;
  for (const auto& f : grid.fields) {
    if (f.values.size() != np * f.components) {
      throw std::invalid_argument("grid field '" + f.name + "' has " + std::to_string(f.values.size()) +
                                  " values for " + std::to_string(np) + " points");
    }
    if (f.components == 1) {
      data_array(point_data, "Float64", f.name, 1, f.values);
    } else {
      std::vector<double> v3(3 * np, 0.0);
      for (size_t k = 0; k < np; ++k)
        for (int c = 0; c < f.components && c < 3; ++c) v3[3 * k + c] = f.values[k * f.components + c];
      data_array(point_data, "Float64", f.name, 3, v3);
    }
  }
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"";
  s += byte_order();
  s += "\" header_type=\"UInt64\">\n";
  s += "  <ImageData WholeExtent=\"" + extent + "\" Origin=\"" + origin + "\" Spacing=\"" + spacing + "\">\n";
  s += "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" +
       number(grid.time) + "</DataArray>\n    </FieldData>\n";
  s += "    <Piece Extent=\"" + extent + "\">\n";
  s += "      <PointData>\n" + point_data + "      </PointData>\n      <CellData>\n      </CellData>\n";
  s += "    </Piece>\n  </ImageData>\n</VTKFile>\n";
  write_file(path, s);
  return s.size();
}

size_t write_grid_csv(const SampledGrid& grid, const std::filesystem::path& path, int digits) {
  static const char* axes[] = {"x", "y", "z"};
  auto num = [digits](double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return std::string(buf);
  };
  std::string s;
  for (int a = 0; a < grid.dim; ++a) s += std::string(a ? "," : "") + axes[a];
  for (const auto& f : grid.fields) {
    if (f.components == 1) {
      s += "," + f.name;
    } else {
      for (int c = 0; c < f.components; ++c) s += std::string(",v") + axes[c];
    }
  }
  s += "\n";
  const size_t np = grid.points();
  for (size_t k = 0; k < np; ++k) {
    for (int a = 0; a < grid.dim; ++a) {
      if (a) s += ',';
      s += num(grid.coordinate(k, a));
    }
    for (const auto& f : grid.fields)
      for (int c = 0; c < f.components; ++c) {
        s += ',';
        s += num(f.values[k * f.components + c]);
      }
    s += "\n";
  }
  write_file(path, s);
  return s.size();
}

void write_pvd(const std::filesystem::path& path, const std::vector<SeriesEntry>& entries) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"";
  s += byte_order();
  s += "\">\n  <Collection>\n";
  for (const auto& e : entries) {
    s += "    <DataSet timestep=\"" + number(e.time) + "\" group=\"\" part=\"0\" file=\"" + xml_escape(e.file) + "\"/>\n";
  }
  s += "  </Collection>\n</VTKFile>\n";
  write_file(path, s);
}

#define SLURRY_VTK_INSTANTIATE(D)                                                                         \
  template std::vector<std::string> default_fields(const Scene<D>&);                                      \
  template std::string unavailable(const Scene<D>&, const std::string&);                                  \
  template size_t write_particles(const Scene<D>&, const std::filesystem::path&, const std::vector<std::string>&); \
  template size_t write_bodies(const Scene<D>&, const std::filesystem::path&);
SLURRY_VTK_INSTANTIATE(2)
SLURRY_VTK_INSTANTIATE(3)

}  // namespace slurry::vtk
