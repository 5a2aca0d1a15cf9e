// SPDX-License-Identifier: MIT
// mocapseg._core: the C++ library as a Python extension (nanobind). The Python package
// (python/mocapseg/__init__.py) wraps it in the documented API; this file only converts values.
//
// Arrays come in without a copy when they are C-contiguous float64 (frames x dimensions) and go out
// as views of the C++ buffers they were read into. Every call that reads files or runs the pipeline
// releases the GIL, so threads segment in parallel.
#include <mocapseg/mocapseg.hpp>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <istream>
#include <limits>
#include <optional>
#include <streambuf>
#include <string>
#include <type_traits>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

// Feature rows as the segmenter reads them: frames x dimensions, row-major float64.
using Rows = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

// A numpy array viewing `values` (rows x cols, row-major), which `owner` keeps alive.
template <class T>
nb::ndarray<nb::numpy, T> view(T* values, std::initializer_list<size_t> shape, nb::handle owner) {
    return nb::ndarray<nb::numpy, T>(values, shape, owner);
}

// A numpy array that owns `values`.
template <class T>
nb::ndarray<nb::numpy, T> owned(std::vector<T> values, std::initializer_list<size_t> shape) {
    auto* heap = new std::vector<T>(std::move(values));
    nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    return nb::ndarray<nb::numpy, T>(heap->data(), shape, owner);
}

// A row-major numpy copy of an Eigen (column-major) matrix whose rows are frames.
nb::ndarray<nb::numpy, double> frames_array(const Eigen::MatrixXd& m) {
    std::vector<double> values(static_cast<size_t>(m.size()));
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(), m.rows(), m.cols()) = m;
    return owned(std::move(values), {static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())});
}

// Options from keyword arguments named like their Options fields (and command-line flags with '_'
// for '-'); `given` is left as it is. As on the command line, a keyword that only one method uses
// selects that method unless `method` is given, and is a TypeError with the other method.
mocapseg::Options options_from(nb::dict given) {
    nb::dict kwargs = nb::steal<nb::dict>(PyDict_Copy(given.ptr()));
    mocapseg::Options options;
    const bool method_given = kwargs.contains("method");
    if (method_given) {   // "kernel" (the default) or "paper", as --method
        const std::string method = nb::cast<std::string>(kwargs["method"]);
        if (method == mocapseg::method_name(mocapseg::Method::paper)) options.method = mocapseg::Method::paper;
        else if (method != mocapseg::method_name(mocapseg::Method::kernel))
            throw mocapseg::OptionError("invalid option 'method': must be \"kernel\" or \"paper\", got \"" + method + "\"");
        PyDict_DelItemString(kwargs.ptr(), "method");
    }
    try {
        options.method = mocapseg::method_for(method_given ? std::optional(options.method) : std::nullopt,
                                              [&kwargs](const mocapseg::OptionField& field) { return kwargs.contains(field.key); });
    } catch (const mocapseg::OptionError& e) {   // a keyword in the wrong call, as Python says of one
        throw nb::type_error(e.what());
    }
    mocapseg::Options::fields(options, [&kwargs](auto& value, const mocapseg::OptionField& field) {
        if (!kwargs.contains(field.key)) return;
        using T = std::decay_t<decltype(value)>;
        nb::object given = kwargs[field.key];
        if constexpr (std::is_floating_point_v<T>) {
            value = nb::cast<T>(nb::float_(given));
        } else {
            if (!PyLong_Check(given.ptr()))
                throw nb::type_error((std::string("option ") + field.key + " must be an integer").c_str());
            // nb::cast would raise a bare std::bad_cast for -1 as an unsigned seed or 2**40 as an int.
            if (!nb::try_cast<T>(given, value))
                throw mocapseg::OptionError("invalid option '" + std::string(field.key) + "' (" + field.name +
                                            "): must be a whole number from " +
                                            std::to_string(std::numeric_limits<T>::min()) + " to " +
                                            std::to_string(std::numeric_limits<T>::max()) + ", got " +
                                            nb::cast<std::string>(nb::str(given)));
        }
        PyDict_DelItemString(kwargs.ptr(), field.key);
    });
    if (nb::len(kwargs) > 0) {
        std::string known = "method";
        mocapseg::Options::fields(options, [&known](auto&, const mocapseg::OptionField& field) {
            known += ", " + std::string(field.key);
        });
        const std::string name = nb::cast<std::string>(nb::str(kwargs.keys()[0]));
        throw nb::type_error(("unknown option '" + name + "'; the options are " + known).c_str());
    }
    mocapseg::validate(options);
    return options;
}

mocapseg::InputOptions input_from(std::optional<std::string> asf, std::optional<std::string> joint_map,
                                  std::optional<std::vector<std::string>> joints, std::optional<double> fps,
                                  std::optional<std::string> animation = std::nullopt) {
    mocapseg::InputOptions input;
    if (animation) input.animation = *animation;
    if (asf) input.asf = *asf;
    if (joint_map) input.joint_map = *joint_map;
    if (joints) input.joints = *joints;
    if (fps) input.fps = *fps;
    return input;
}

// A motion file read into feature rows.
struct Motion {
    std::vector<double> features;
    long frames = 0;
    int dimension = 0;
    double fps = 0.0;
    std::string path;
    std::vector<std::string> joints;
};

Motion read_motion(mocapseg::MotionSource& source, const mocapseg::InputOptions& input) {
    Motion m;
    m.path = source.path();
    m.dimension = source.dimension();
    m.fps = source.fps();
    m.joints = input.joints;
    std::vector<double> row(static_cast<std::size_t>(m.dimension));
    while (source.next(row.data())) {
        m.features.insert(m.features.end(), row.begin(), row.end());
        ++m.frames;
    }
    m.features.shrink_to_fit();
    return m;
}

// A Python file object (anything with read(n) returning bytes: open(..., "rb"), fsspec files) as a
// stream buffer, so that the readers stream it in chunks as they do a file. The GIL is taken only
// around each read(), so other threads run meanwhile. Files with readinto() (every io and fsspec
// file) fill the readers' buffer directly: a bytes object of a chunk per read costs a fresh mapping
// of 1 MiB where malloc's trim threshold is fixed, as Dask's workers set it (a third more system
// time per file there).
class PythonFileBuffer : public std::streambuf {
public:
    PythonFileBuffer(nb::object file, std::string name)
        : file_(file), read_(file.attr("read")), readinto_(nb::getattr(file, "readinto", nb::none())), name_(std::move(name)) {}

protected:
    std::streamsize xsgetn(char* into, std::streamsize size) override {
        nb::gil_scoped_acquire gil;
        std::string failure;
        try {
            if (!readinto_.is_none()) {
                try {
                    return read_into(into, size);
                } catch (nb::python_error& e) {
                    if (!e.matches(PyExc_NotImplementedError)) throw;
                    readinto_ = nb::none();   // a file of read() alone, whose base class only declares readinto()
                }
            }
            const nb::object chunk = read_(size);
            if (!nb::isinstance<nb::bytes>(chunk))
                throw mocapseg::Error(name_, "expected bytes from read(), found " + nb::cast<std::string>(nb::str(chunk.type().attr("__name__"))));
            const nb::bytes bytes = nb::borrow<nb::bytes>(chunk);
            const auto got = static_cast<std::streamsize>(std::min<size_t>(bytes.size(), static_cast<size_t>(size)));
            std::memcpy(into, bytes.c_str(), static_cast<size_t>(got));
            return got;
        } catch (nb::python_error& e) {   // e.g. "OSError: connection reset by peer", without the traceback
            const std::string message = nb::cast<std::string>(nb::str(e.value()));
            failure = nb::cast<std::string>(e.type().attr("__name__")) + (message.empty() ? "" : ": " + message);
            failure = failure.substr(0, failure.find('\n'));
        }
        throw mocapseg::Error(name_, "cannot read: " + failure);
    }

    // Seeking goes to the file's own seek(), so that the readers learn its size (to bound what they
    // reserve by) from files that can seek; those that cannot give -1, a size unknown.
    pos_type seekoff(off_type offset, std::ios_base::seekdir dir, std::ios_base::openmode) override {
        nb::gil_scoped_acquire gil;
        const int whence = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? 1 : 2;
        try {
            return pos_type(off_type(nb::cast<long long>(file_.attr("seek")(static_cast<long long>(offset), whence))));
        } catch (nb::python_error&) {
            return pos_type(off_type(-1));
        } catch (nb::cast_error&) {
            return pos_type(off_type(-1));
        }
    }
    pos_type seekpos(pos_type position, std::ios_base::openmode mode) override {
        return seekoff(off_type(position), std::ios_base::beg, mode);
    }

private:
    // readinto() of a memoryview over the readers' buffer, released after the call so that the file
    // cannot keep it past this read.
    std::streamsize read_into(char* into, std::streamsize size) {
        const nb::object view = nb::steal(PyMemoryView_FromMemory(into, static_cast<Py_ssize_t>(size), PyBUF_WRITE));
        if (!view.is_valid())
            throw nb::python_error();
        nb::object count;
        try {
            count = readinto_(view);
        } catch (...) {
            view.attr("release")();
            throw;
        }
        view.attr("release")();
        if (!nb::isinstance<nb::int_>(count))   // None: a non-blocking file with nothing yet
            throw mocapseg::Error(name_, "expected a count of bytes from readinto(), found " + nb::cast<std::string>(nb::str(count.type().attr("__name__"))));
        const long long got = nb::cast<long long>(count);
        if (got < 0 || got > static_cast<long long>(size))
            throw mocapseg::Error(name_, "cannot read: readinto() returned " + std::to_string(got) + " for a buffer of " + std::to_string(size) + " bytes");
        return static_cast<std::streamsize>(got);
    }

    nb::object file_;
    nb::object read_;
    nb::object readinto_;
    std::string name_;
};

// Motion given as bytes (read in place: a bytes object cannot change, and the caller's reference
// keeps it alive while the GIL is released) or as a Python file object (read in chunks). `format`
// "amc" or "bvh", or None to decide by the name's extension as for files; `asf` a path, the
// skeleton's bytes, or None.
struct PythonInput {
    std::string_view data;
    std::optional<PythonFileBuffer> file;
    std::optional<std::istream> file_stream;
    std::string name;
    mocapseg::MotionFormat format = mocapseg::MotionFormat::amc;
    mocapseg::InputOptions input;
    std::string_view asf_text;
    std::string asf_name;
    bool asf_given_as_bytes = false;

    PythonInput(nb::object source, std::string source_name, std::optional<std::string> format_name, nb::object asf,
                std::optional<std::string> given_asf_name, mocapseg::InputOptions options)
        : name(std::move(source_name)), input(std::move(options)) {
        if (nb::isinstance<nb::bytes>(source)) {
            const nb::bytes bytes = nb::borrow<nb::bytes>(source);
            data = std::string_view(bytes.c_str(), bytes.size());
        } else {
            file_stream.emplace(&file.emplace(source, name));
        }
        if (!format_name) {
            format = mocapseg::require_motion_format(name);
        } else if (*format_name == "bvh") {
            format = mocapseg::MotionFormat::bvh;
        } else if (*format_name != "amc") {
            throw mocapseg::OptionError("invalid option 'format': expected \"amc\" or \"bvh\", found \"" + *format_name + "\"");
        }
        if (nb::isinstance<nb::bytes>(asf)) {
            const nb::bytes text = nb::borrow<nb::bytes>(asf);
            asf_text = std::string_view(text.c_str(), text.size());
            asf_name = given_asf_name ? *given_asf_name : "<asf bytes>";
            asf_given_as_bytes = true;
        } else if (!asf.is_none()) {
            input.asf = nb::cast<std::string>(asf);
        }
    }

    // Call without the GIL.
    mocapseg::MotionSource open() {
        if (asf_given_as_bytes) input.skeleton = mocapseg::parse_asf(asf_text, asf_name);
        if (file_stream) return mocapseg::MotionSource(*file_stream, name, format, input);
        return mocapseg::MotionSource(data, name, format, input);
    }
};

nb::tuple summary_arrays(const mocapseg::Segmentation& s) {
    const size_t n = s.summaries.size();
    const size_t d = n ? s.summaries.front().pose.size() : 0, k = n ? s.summaries.front().subspace.size() : 0;
    std::vector<float> pose, motion, subspace;
    for (const mocapseg::SegmentSummary& summary : s.summaries) {
        pose.insert(pose.end(), summary.pose.begin(), summary.pose.end());
        motion.insert(motion.end(), summary.motion.begin(), summary.motion.end());
        subspace.insert(subspace.end(), summary.subspace.begin(), summary.subspace.end());
    }
    return nb::make_tuple(owned(std::move(pose), {n, d}), owned(std::move(motion), {n, d}), owned(std::move(subspace), {n, k}));
}

using SummaryRows = nb::ndarray<const float, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

std::vector<float> row_of(const SummaryRows& rows, size_t i) {
    const float* begin = rows.data() + i * rows.shape(1);
    return std::vector<float>(begin, begin + rows.shape(1));
}

mocapseg::Fit fit_rows(const Rows& rows, double fps, const mocapseg::Options& options) {
    mocapseg::Segmenter segmenter(options, static_cast<int>(rows.shape(1)), fps);
    const double* data = rows.data();
    const auto dimension = rows.shape(1);
    segmenter.reserve(static_cast<long>(rows.shape(0)));
    for (size_t f = 0; f < rows.shape(0); ++f) segmenter.push(data + f * dimension);
    return segmenter.fit();
}

const char* dof_name(mocapseg::Dof dof) {
    static const char* names[] = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
    return names[static_cast<int>(dof)];
}

const char* channel_name(mocapseg::BvhChannel channel) {
    static const char* names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    return names[static_cast<int>(channel)];
}

nb::dict skeleton_dict(const mocapseg::Skeleton& s) {
    nb::list bones;
    for (const mocapseg::Bone& b : s.bones) {
        nb::list dofs;
        for (mocapseg::Dof d : b.dofs) dofs.append(dof_name(d));
        nb::dict bone;
        bone["name"] = b.name;
        bone["parent"] = b.parent < 0 ? nb::none() : nb::cast(s.bones[static_cast<size_t>(b.parent)].name);
        bone["dofs"] = dofs;
        bone["length"] = b.length;
        bone["direction"] = nb::make_tuple(b.direction.x(), b.direction.y(), b.direction.z());
        bones.append(bone);
    }
    nb::dict d;
    d["name"] = s.name;
    d["degrees"] = s.degrees;
    d["bones"] = bones;
    return d;
}

std::vector<long> cut_frames(const mocapseg::Segmentation& s) {
    std::vector<long> frames;
    for (const mocapseg::Cut& c : s.cuts) frames.push_back(c.frame);
    return frames;
}

// The fields of TrialMetrics or CutScores under their names (accuracy, false_alarm, ...); NaN stays NaN.
template <class Metrics>
nb::dict metrics_dict(const Metrics& m) {
    nb::dict d;
    Metrics::fields([&](auto member, const mocapseg::MetricField& field) {
        const auto& value = m.*member;
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, mocapseg::CutScores>) d[field.name] = metrics_dict(value);
        else d[field.name] = value;
    });
    return d;
}

}  // namespace

NB_MODULE(_core, m) {
    m.doc() = "mocapseg's C++ library; use the mocapseg package, which documents and wraps these.";

    // mocapseg.Error: a ValueError carrying .file, .line and .message (None where they do not apply).
    static nb::object error_type = nb::steal(PyErr_NewExceptionWithDoc(
        "mocapseg.Error",
        "A mocapseg failure: unreadable or malformed input, options that cannot work.\n\n"
        "str(error) is one line 'FILE:LINE: message'; .file and .line are None where none applies,\n"
        ".message is the text without the location.",
        PyExc_ValueError, nullptr));
    m.attr("Error") = error_type;
    nb::register_exception_translator([](const std::exception_ptr& p, void*) {
        try {
            std::rethrow_exception(p);
        } catch (const mocapseg::Error& e) {
            nb::object error = error_type(e.what());
            error.attr("file") = e.file().empty() ? nb::none() : nb::cast(e.file());
            error.attr("line") = e.line() > 0 ? nb::cast(e.line()) : nb::none();
            error.attr("message") = e.message();
            PyErr_SetObject(error_type.ptr(), error.ptr());
        }
    });

    m.def("option_fields", [] {
        nb::list fields;
        const mocapseg::Options defaults;
        mocapseg::Options::fields(defaults, [&fields](const auto& value, const mocapseg::OptionField& field) {
            const std::optional<mocapseg::Method> method = mocapseg::method_of(field);
            fields.append(nb::make_tuple(field.key, value, field.help, field.rule,
                                         method ? nb::cast(mocapseg::method_name(*method)) : nb::none()));
        });
        return fields;
    }, "Every pipeline option as (name, default, meaning, allowed values, the method that alone uses it or None), "
       "in pipeline order.");
    m.def("validate_options", [](nb::dict kwargs) {
        options_from(kwargs);
    }, "kwargs"_a, "Raises Error (or TypeError for an unknown name) unless every option can work.");
    m.def("default_joints", [] { return mocapseg::default_joints(); }, "The 14 feature joints of the paper.");

    nb::class_<Motion>(m, "Motion", "A motion file's per-frame features: 4 quaternion values per joint.")
        .def_prop_ro("features", [](nb::handle self) {
            Motion& motion = nb::cast<Motion&>(self);
            return view(motion.features.data(), {static_cast<size_t>(motion.frames), static_cast<size_t>(motion.dimension)}, self);
        }, nb::rv_policy::reference_internal, "frames x (4 x joints) float64, a view of the read buffer (no copy).")
        .def_ro("fps", &Motion::fps, "frames per second (AMC: 120 unless given; BVH: from Frame Time)")
        .def_ro("frames", &Motion::frames, "number of frames")
        .def_ro("path", &Motion::path, "the file read")
        .def_ro("joints", &Motion::joints, "the feature joints, in column order (4 columns each: w, x, y, z)")
        .def("__repr__", [](const Motion& motion) {
            return "Motion('" + motion.path + "', frames=" + std::to_string(motion.frames) + ", fps=" +
                   mocapseg::detail::shortest(motion.fps) + ")";
        });

    m.def("read", [](const std::string& path, std::optional<std::string> asf, std::optional<std::string> joint_map,
                     std::optional<std::vector<std::string>> joints, std::optional<double> fps,
                     std::optional<std::string> animation) {
        const mocapseg::InputOptions input = input_from(asf, joint_map, joints, fps, animation);
        nb::gil_scoped_release release;
        mocapseg::MotionSource source(path, input);
        return read_motion(source, input);
    }, "path"_a, "asf"_a = nb::none(), "joint_map"_a = nb::none(), "joints"_a = nb::none(), "fps"_a = nb::none(),
       "animation"_a = nb::none());

    m.def("read_scene", [](const std::string& path) {
        std::vector<mocapseg::SceneAnimation> animations;
        {
            nb::gil_scoped_release release;
            animations = mocapseg::read_scene(path);
        }
        nb::list list;
        for (const mocapseg::SceneAnimation& a : animations) {
            nb::dict entry;
            entry["index"] = a.index;
            entry["name"] = a.name;
            entry["duration"] = a.duration;
            entry["channels"] = a.channels;
            entry["keys"] = a.keys;
            entry["key_rate"] = a.key_rate;
            list.append(entry);
        }
        return list;
    }, "path"_a, "The animations of an FBX/glTF/Collada scene, as dicts.");

    m.def("convert_to_bvh", [](const std::string& path, const std::string& output, std::optional<std::string> asf,
                               std::optional<std::string> animation, std::optional<double> fps) {
        const mocapseg::InputOptions input = input_from(asf, std::nullopt, std::nullopt, fps, animation);
        nb::gil_scoped_release release;
        mocapseg::write_file_atomically(output, mocapseg::convert_to_bvh(path, input));
    }, "path"_a, "output"_a, "asf"_a = nb::none(), "animation"_a = nb::none(), "fps"_a = nb::none(),
       "Writes the motion at `path` (AMC or a scene) as the BVH file `output`, atomically.");

    m.def("read_bytes", [](nb::object data, std::string name, std::optional<std::string> format, nb::object asf,
                           std::optional<std::string> asf_name, std::optional<std::string> joint_map,
                           std::optional<std::vector<std::string>> joints, std::optional<double> fps) {
        PythonInput source_input(data, std::move(name), format, asf, asf_name, input_from(std::nullopt, joint_map, joints, fps));
        nb::gil_scoped_release release;
        mocapseg::MotionSource source = source_input.open();
        return read_motion(source, source_input.input);
    }, "data"_a, "name"_a, "format"_a, "asf"_a = nb::none(), "asf_name"_a = nb::none(), "joint_map"_a = nb::none(),
       "joints"_a = nb::none(), "fps"_a = nb::none(),
       "Reads motion text from bytes (in place) or a binary file object; `name` is what errors name. asf: a path or bytes.");

    m.def("fit_bytes", [](nb::object data, std::string name, std::optional<std::string> format, nb::dict options, nb::object asf,
                          std::optional<std::string> asf_name, std::optional<std::string> joint_map,
                          std::optional<std::vector<std::string>> joints, std::optional<double> fps) {
        const mocapseg::Options o = options_from(options);
        PythonInput source_input(data, std::move(name), format, asf, asf_name, input_from(std::nullopt, joint_map, joints, fps));
        nb::gil_scoped_release release;
        mocapseg::MotionSource source = source_input.open();
        return mocapseg::fit_source(source, o);
    }, "data"_a, "name"_a, "format"_a, "options"_a, "asf"_a = nb::none(), "asf_name"_a = nb::none(),
       "joint_map"_a = nb::none(), "joints"_a = nb::none(), "fps"_a = nb::none(),
       "Fits motion text from bytes or a binary file object, as fit_file does a file.");

    m.def("read_asf", [](const std::string& path) {
        mocapseg::Skeleton skeleton;
        {
            nb::gil_scoped_release release;
            skeleton = mocapseg::read_asf(path);
        }
        return skeleton_dict(skeleton);
    }, "path"_a);

    m.def("read_amc", [](const std::string& path, std::optional<std::string> asf) {
        mocapseg::AmcMotion motion;
        mocapseg::Skeleton skeleton;
        {
            nb::gil_scoped_release release;
            skeleton = mocapseg::read_asf(asf ? *asf : mocapseg::find_skeleton(path));
            motion = mocapseg::read_amc(path, skeleton);
        }
        nb::list columns;
        for (int b : motion.bones_present)
            for (mocapseg::Dof d : skeleton.bones[static_cast<size_t>(b)].dofs)
                columns.append(skeleton.bones[static_cast<size_t>(b)].name + "." + dof_name(d));
        nb::dict d;
        d["values"] = frames_array(motion.values);
        d["columns"] = columns;
        const size_t frames = motion.frame_numbers.size();
        d["frame_numbers"] = owned(std::move(motion.frame_numbers), {frames});
        d["degrees"] = motion.degrees;
        d["skeleton"] = skeleton_dict(skeleton);
        return d;
    }, "path"_a, "asf"_a = nb::none());

    m.def("read_bvh", [](const std::string& path) {
        mocapseg::BvhMotion motion;
        {
            nb::gil_scoped_release release;
            motion = mocapseg::read_bvh(path);
        }
        nb::list columns, joints;
        for (const mocapseg::BvhJoint& j : motion.hierarchy.joints) {
            nb::dict joint;
            joint["name"] = j.name;
            joint["parent"] = j.parent < 0 ? nb::none() : nb::cast(motion.hierarchy.joints[static_cast<size_t>(j.parent)].name);
            joint["offset"] = nb::make_tuple(j.offset.x(), j.offset.y(), j.offset.z());
            joints.append(joint);
            for (mocapseg::BvhChannel c : j.channels) columns.append(j.name + "." + channel_name(c));
        }
        nb::dict d;
        d["values"] = frames_array(motion.values);
        d["columns"] = columns;
        d["joints"] = joints;
        d["frame_time"] = motion.frame_time;
        d["fps"] = mocapseg::bvh_frame_rate(motion.frame_time);
        return d;
    }, "path"_a);

    nb::class_<mocapseg::Segmentation>(m, "Segmentation", "Cuts and segments of one recording.")
        .def_ro("frames", &mocapseg::Segmentation::frames)
        .def_ro("fps", &mocapseg::Segmentation::fps)
        .def_ro("clips", &mocapseg::Segmentation::clips)
        .def_prop_ro("cuts", [](const mocapseg::Segmentation& s) {
            std::vector<long> frames = cut_frames(s);
            const size_t n = frames.size();
            return owned(std::move(frames), {n});
        }, nb::rv_policy::move, "1-based first frame of each new segment")
        .def_prop_ro("segment_table", [](const mocapseg::Segmentation& s) {
            std::vector<long> bounds;
            std::vector<double> times;
            std::vector<int> clusters, behaviours;
            nb::list names;
            for (const mocapseg::Segment& g : s.segments) {
                bounds.insert(bounds.end(), {g.start_frame, g.end_frame});
                times.insert(times.end(), {g.start_s, g.end_s});
                clusters.push_back(g.cluster);
                behaviours.push_back(g.behaviour);
                names.append(mocapseg::segment_name(s, g));
            }
            const size_t n = clusters.size();
            return nb::make_tuple(owned(std::move(bounds), {n, 2}), owned(std::move(times), {n, 2}),
                                  owned(std::move(clusters), {n}), owned(std::move(behaviours), {n}), names);
        }, "(frames n x 2: first, last; seconds n x 2: start, end; k-means clusters n (-1: kernel method); "
           "behaviour ids n (-1: none); names)")
        .def("to_json", [](const mocapseg::Segmentation& s, nb::dict options, const std::string& input) {
            return mocapseg::to_json(s, mocapseg::parameters(options_from(options)), input);
        }, "options"_a, "input"_a)
        .def("to_csv", &mocapseg::to_csv)
        .def("to_eaf", [](const mocapseg::Segmentation& s, const std::string& media) { return mocapseg::to_eaf(s, media); },
             "media"_a)
        .def("to_labels", &mocapseg::to_labels);

    nb::class_<mocapseg::Fit>(m, "Fit", "A recording taken through the costly part of its method: the kernel method's "
                                        "change points, placement and scores, or the paper method's spectral embedding.")
        .def("segment", [](const mocapseg::Fit& fit, std::optional<long> cuts) {
            nb::gil_scoped_release release;
            return cuts ? fit.segment(*cuts) : fit.segment();
        }, "cuts"_a = nb::none(), "The method's segmentation, or one with exactly `cuts` cuts.")
        .def_prop_ro("frames", &mocapseg::Fit::frames)
        .def_prop_ro("fps", &mocapseg::Fit::fps)
        .def_prop_ro("clips", &mocapseg::Fit::clips)
        .def_prop_ro("embedding", [](nb::handle self) {
            const mocapseg::Fit& fit = nb::cast<const mocapseg::Fit&>(self);
            const Eigen::MatrixXd& v = fit.embedding().vectors;   // column-major: a Fortran-order view
            return nb::ndarray<nb::numpy, const double, nb::f_contig>(
                v.data(), {static_cast<size_t>(v.rows()), static_cast<size_t>(v.cols())}, self);
        }, nb::rv_policy::reference_internal, "paper method: the clips x m spectral embedding (a read-only view)")
        .def_prop_ro("clip_means", [](nb::handle self) {
            const mocapseg::Fit& fit = nb::cast<const mocapseg::Fit&>(self);
            const Eigen::MatrixXd& v = fit.clip_means();   // column-major: a Fortran-order view
            return nb::ndarray<nb::numpy, const double, nb::f_contig>(
                v.data(), {static_cast<size_t>(v.rows()), static_cast<size_t>(v.cols())}, self);
        }, nb::rv_policy::reference_internal, "kernel method: each clip's mean feature row, clips x dimensions (a read-only view)");

    m.def("fit_rows", [](Rows rows, double fps, nb::dict options) {
        const mocapseg::Options o = options_from(options);
        nb::gil_scoped_release release;
        return fit_rows(rows, fps, o);
    }, "rows"_a.noconvert(), "fps"_a, "options"_a, "Fits C-contiguous float64 rows (frames x dimensions), read in place.");

    m.def("fit_file", [](const std::string& path, nb::dict options, std::optional<std::string> asf,
                         std::optional<std::string> joint_map, std::optional<std::vector<std::string>> joints,
                         std::optional<double> fps, std::optional<std::string> animation) {
        const mocapseg::Options o = options_from(options);
        const mocapseg::InputOptions input = input_from(asf, joint_map, joints, fps, animation);
        nb::gil_scoped_release release;
        return mocapseg::fit_file(path, o, input);
    }, "path"_a, "options"_a, "asf"_a = nb::none(), "joint_map"_a = nb::none(), "joints"_a = nb::none(),
       "fps"_a = nb::none(), "animation"_a = nb::none());

    m.def("evaluate", [](const mocapseg::Segmentation& s, const std::string& truth_path, std::optional<std::string> trial,
                         double tolerance_s) {
        mocapseg::TruthSet truth;
        {
            nb::gil_scoped_release release;
            truth = mocapseg::read_truth(truth_path);
        }
        std::string name;
        if (trial) name = *trial;
        else if (truth.size() == 1) name = truth.begin()->first;
        else throw mocapseg::Error(truth_path, "holds " + std::to_string(truth.size()) +
                                               " trials; say which with trial=\"86_01\"");
        const auto found = truth.find(name);
        if (found == truth.end()) throw mocapseg::Error(truth_path, "has no truth for trial '" + name + "'");
        mocapseg::EvalOptions options;
        options.tolerance_s = tolerance_s;
        return metrics_dict(mocapseg::evaluate_trial(mocapseg::to_prediction(s), found->second, options));
    }, "segmentation"_a, "truth_path"_a, "trial"_a = nb::none(), "tolerance_s"_a = 0.5);

    m.def("group_behaviours", [](std::vector<mocapseg::Segmentation*> batch, nb::dict options) {
        // With the GIL held: the segmentations belong to live Results that other threads may read.
        mocapseg::group_behaviours(batch, options_from(options).behaviours);
    }, "batch"_a, "options"_a,
       "Regroups the segments of several segmentations in place into one behaviour space (the CLI's --shared-behaviours).");

    m.def("cut_scores", [](const mocapseg::Segmentation& s) {
        std::vector<double> scores;
        for (const mocapseg::Cut& c : s.cuts) scores.push_back(c.score);
        const size_t n = scores.size();
        return owned(std::move(scores), {n});
    }, "segmentation"_a, "Each cut's score, NaN where the method gives none (the paper's).");
    m.def("behaviour_label", [](int id) { return mocapseg::behaviour_name(mocapseg::Segmentation{}, id); }, "id"_a,
          "What outputs call behaviour `id` when no names are given: \"B<id>\".");
    m.def("segment_summaries", &summary_arrays, "segmentation"_a,
          "Each segment's behaviour summary as float32 arrays (pose n x d, motion n x d, subspace n x k).");
    m.def("group_summaries", [](std::vector<nb::tuple> recordings, nb::dict options) {
        const mocapseg::BehaviourOptions behaviours = options_from(options).behaviours;
        std::vector<std::vector<mocapseg::SegmentSummary>> summaries;
        for (const nb::tuple& arrays : recordings) {
            const auto pose = nb::cast<SummaryRows>(arrays[0]), motion = nb::cast<SummaryRows>(arrays[1]),
                       subspace = nb::cast<SummaryRows>(arrays[2]);
            if (motion.shape(0) != pose.shape(0) || subspace.shape(0) != pose.shape(0))
                throw mocapseg::Error("group_summaries: expected as many motion and subspace rows as pose rows");
            std::vector<mocapseg::SegmentSummary>& recording = summaries.emplace_back();
            for (size_t i = 0; i < pose.shape(0); ++i) recording.push_back({row_of(pose, i), row_of(motion, i), row_of(subspace, i)});
        }
        std::vector<std::vector<int>> ids;
        {
            nb::gil_scoped_release release;
            ids = mocapseg::group_summaries(summaries, behaviours);
        }
        nb::list out;
        for (std::vector<int>& recording : ids) {
            const size_t n = recording.size();
            out.append(owned(std::move(recording), {n}));
        }
        return out;
    }, "recordings"_a, "options"_a,
       "Behaviour ids across recordings from their segment_summaries(), as group_behaviours gives them.");
    m.def("motion_format", [](const std::string& path) -> std::optional<std::string> {
        const std::optional<mocapseg::MotionFormat> format = mocapseg::motion_format(path);
        if (!format) return std::nullopt;
        return *format == mocapseg::MotionFormat::amc ? "amc" : "bvh";
    }, "path"_a, "\"amc\" or \"bvh\" by the path's extension (any case), None for anything else.");
    m.def("choose_skeleton", &mocapseg::choose_skeleton, "amc_path"_a, "folder_files"_a,
          "find_skeleton's rule on a listing of the AMC's folder (any storage): the skeleton's path.");

    m.def("trial_name", &mocapseg::trial_name, "path"_a, "The trial a path names: '86_01' for '/data/86_01.amc'.");
}
