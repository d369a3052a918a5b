// The field order of every message, written once for the four wire classes of wire.h: `Io` is
// a reader (fields are filled) or a writer (fields are written), and `M` is the message or a
// const message accordingly. Order and types follow the ROS message definitions.
#pragma once

#include <strata/rosmsg/codec.h>
#include <strata/rosmsg/messages.h>

#include <cstddef>
#include <type_traits>
#include <vector>

namespace strata::rosmsg::layout {

/// A sequence of structs: `minBytes` is the smallest encoding of one element (bounds the count).
template <class Io, class V, class Fn>
void structs(Io& io, V& v, std::size_t minBytes, Fn&& each) {
  if constexpr (Io::kReading) {
    v.resize(io.count(minBytes));
  } else {
    io.count(v.size());
  }
  for (auto& e : v) each(e);
}

template <class Io, class M>
void header(Io& io, M& h) {
  if constexpr (Io::kHeaderHasSeq) io.value(h.seq);
  io.time(h.stamp);
  io.text(h.frameId);
}

template <class Io, class M>
void vector3(Io& io, M& v) {
  io.value(v.x);
  io.value(v.y);
  io.value(v.z);
}

template <class Io, class M>
void quaternion(Io& io, M& q) {
  io.value(q.x);
  io.value(q.y);
  io.value(q.z);
  io.value(q.w);
}

template <class Io, class M>
void pose(Io& io, M& p) {
  vector3(io, p.position);
  quaternion(io, p.orientation);
}

template <class Io, class M>
void transformStamped(Io& io, M& t) {
  header(io, t.header);
  io.text(t.childFrameId);
  vector3(io, t.transform.translation);
  quaternion(io, t.transform.rotation);
}

template <class Io, class M>
void poseStamped(Io& io, M& p) {
  header(io, p.header);
  pose(io, p.pose);
}

template <class Io, class M>
void poseWithCovariance(Io& io, M& p) {
  pose(io, p.pose);
  io.fixed(p.covariance);
}

/// sensor_msgs/PointCloud2, its point bytes handled by `data()` (copied or viewed).
template <class Io, class M, class Data>
void pointCloud2(Io& io, M& m, Data&& data) {
  header(io, m.header);
  io.value(m.height);
  io.value(m.width);
  structs(io, m.fields, 13, [&](auto& f) {
    io.text(f.name);
    io.value(f.offset);
    io.value(f.datatype);
    io.value(f.count);
  });
  io.value(m.isBigendian);
  io.value(m.pointStep);
  io.value(m.rowStep);
  data();
  io.value(m.isDense);
}

/// A PointCloud2 being decoded without copying its point bytes (codec.h's decodeInPlace).
struct PointCloud2InPlace {
  PointCloud2& cloud;
  BytesView& points;
};

template <class Io, class M>
void message(Io& io, M& m) {
  using T = std::remove_const_t<M>;
  if constexpr (std::is_same_v<T, LaserScan>) {
    header(io, m.header);
    io.value(m.angleMin);
    io.value(m.angleMax);
    io.value(m.angleIncrement);
    io.value(m.timeIncrement);
    io.value(m.scanTime);
    io.value(m.rangeMin);
    io.value(m.rangeMax);
    io.numbers(m.ranges);
    io.numbers(m.intensities);
  } else if constexpr (std::is_same_v<T, PointCloud2>) {
    pointCloud2(io, m, [&] { io.numbers(m.data); });
  } else if constexpr (std::is_same_v<T, PointCloud2InPlace>) {
    pointCloud2(io, m.cloud, [&] { io.bytesInPlace(m.points.data, m.points.size); });
  } else if constexpr (std::is_same_v<T, Imu>) {
    header(io, m.header);
    quaternion(io, m.orientation);
    io.fixed(m.orientationCovariance);
    vector3(io, m.angularVelocity);
    io.fixed(m.angularVelocityCovariance);
    vector3(io, m.linearAcceleration);
    io.fixed(m.linearAccelerationCovariance);
  } else if constexpr (std::is_same_v<T, Odometry>) {
    header(io, m.header);
    io.text(m.childFrameId);
    poseWithCovariance(io, m.pose);
    vector3(io, m.twist.twist.linear);
    vector3(io, m.twist.twist.angular);
    io.fixed(m.twist.covariance);
  } else if constexpr (std::is_same_v<T, TransformStamped>) {
    transformStamped(io, m);
  } else if constexpr (std::is_same_v<T, TFMessage>) {
    structs(io, m.transforms, 16, [&](auto& t) { transformStamped(io, t); });
  } else if constexpr (std::is_same_v<T, PoseStamped>) {
    poseStamped(io, m);
  } else if constexpr (std::is_same_v<T, PoseWithCovarianceStamped>) {
    header(io, m.header);
    poseWithCovariance(io, m.pose);
  } else if constexpr (std::is_same_v<T, Path>) {
    header(io, m.header);
    structs(io, m.poses, 16, [&](auto& p) { poseStamped(io, p); });
  } else if constexpr (std::is_same_v<T, OccupancyGrid>) {
    header(io, m.header);
    io.time(m.info.mapLoadTime);
    io.value(m.info.resolution);
    io.value(m.info.width);
    io.value(m.info.height);
    pose(io, m.info.origin);
    io.numbers(m.data);
  } else if constexpr (std::is_same_v<T, String>) {
    io.text(m.data);
  } else {
    static_assert(sizeof(T) == 0, "no layout for this message type");
  }
}

}  // namespace strata::rosmsg::layout
