/* A third-party comap slave written from docs/wire-contract.md and the IDL (idl/) alone:
 * plain C11 on Cyclone DDS's C API and the C types idlc generates from the IDL; no comap
 * header or library. It joins a domain, sends heartbeats on comap/status, computes range images of
 * a rotating scanner in a box room, publishes them on comap/scan, waits for each one's
 * acknowledgement on comap/scan_ack, republishes what is not acknowledged in time and exits 0
 * only when every scan is stored (and the deliberately invalid one, if asked for, rejected).
 *
 * The scanner model (docs/wire-contract.md, "comap/scan: the range image and its frames"): in the
 * sensor frame the beam of pixel (row r, column c) points along (cos theta_c, sin theta_c cos
 * phi_r, sin theta_c sin phi_r): the sensor's x axis is the axis the 2D scanner turns about, theta
 * the fan angle from it, phi the turn. A point in the world is
 * T_world_robot * T_robot_sensor * (range * direction). This client's scanner has a
 * full-circle fan turned through half a revolution, mounted with its axis upright. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "scan.h"
#include "status.h"

#define MAX_SCANS 1000

static const double kPi = 3.14159265358979323846;

/* The room: an axis-aligned box [0, L] x [0, W] x [0, H] in the world frame, with a window
 * (no return: glass) in the wall x = L. */
static const double kRoom[3] = {8.0, 6.0, 3.0};
static const double kWindowY[2] = {2.0, 4.0};
static const double kWindowZ[2] = {1.0, 2.0};

typedef struct Options {
  int domain;
  const char* config;
  const char* robot;
  int scans;
  int first_seq;
  int rows;
  int cols;
  bool reject_one;
  bool default_partition;
  const char* partition; /* NULL: robot.<id> */
  bool no_wait;
  double resend_after_s;
  double timeout_s;
} Options;

static void usage(FILE* out) {
  fprintf(out,
          "usage: robot_client --domain ID [--config CYCLONE_CONFIG] [--robot ID] [--scans N]\n"
          "         [--first-seq S] [--rows R] [--cols C] [--reject-one] [--resend-after SEC]\n"
          "         [--timeout SEC] [--default-partition | --partition NAME] [--no-wait]\n"
          "  --reject-one         also sends one scan with a non-rigid pose, which must come\n"
          "                       back ACK_REJECTED (non_rigid_pose)\n"
          "  --default-partition  publish scans and heartbeats in the default partition, not\n"
          "                       in the robot's own (robot.<id>)\n"
          "  --partition NAME     publish them in NAME instead (another robot's partition is\n"
          "                       not this robot's: the master drops such scans unseen)\n"
          "  --no-wait            publish at once, before a master is there (the scans wait in\n"
          "                       the writer's transient-local history)\n");
}

static bool parse_int(const char* text, long lo, long hi, int* out) {
  char* end = NULL;
  errno = 0;
  const long v = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return false;
  *out = (int)v;
  return true;
}

static bool parse_seconds(const char* text, double* out) {
  char* end = NULL;
  const double v = strtod(text, &end);
  if (end == text || *end != '\0' || !(v > 0.0) || v > 3600.0) return false;
  *out = v;
  return true;
}

/* A robot id as the contract allows: 1..32 characters (the IDL's string<32>) of [A-Za-z0-9_.-]. */
static bool valid_robot_id(const char* id) {
  const size_t n = strlen(id);
  if (n < 1 || n > 32) return false;
  for (size_t i = 0; i < n; ++i) {
    const char c = id[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

static int parse_options(int argc, char** argv, Options* o) {
  *o = (Options){.domain = -1,
                 .config = "",
                 .robot = "outsider-1",
                 .scans = 5,
                 .first_seq = 1,
                 .rows = 90,
                 .cols = 240,
                 .reject_one = false,
                 .default_partition = false,
                 .partition = NULL,
                 .no_wait = false,
                 .resend_after_s = 2.0,
                 .timeout_s = 30.0};
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    bool ok = true;
    if (strcmp(a, "--help") == 0) {
      usage(stdout);
      exit(0);
    } else if (strcmp(a, "--reject-one") == 0) {
      o->reject_one = true;
      continue;
    } else if (strcmp(a, "--default-partition") == 0) {
      o->default_partition = true;
      continue;
    } else if (strcmp(a, "--no-wait") == 0) {
      o->no_wait = true;
      continue;
    } else if (v == NULL) {
      fprintf(stderr, "robot_client: %s needs a value\n", a);
      return 2;
    } else if (strcmp(a, "--domain") == 0) {
      ok = parse_int(v, 0, 230, &o->domain);
    } else if (strcmp(a, "--partition") == 0) {
      o->partition = v;
      ok = strlen(v) > 0 && strlen(v) < 64;
    } else if (strcmp(a, "--config") == 0) {
      o->config = v;
    } else if (strcmp(a, "--robot") == 0) {
      o->robot = v;
      ok = valid_robot_id(v);
    } else if (strcmp(a, "--scans") == 0) {
      ok = parse_int(v, 1, MAX_SCANS, &o->scans);
    } else if (strcmp(a, "--first-seq") == 0) {
      ok = parse_int(v, 0, 1000000000, &o->first_seq);
    } else if (strcmp(a, "--rows") == 0) {
      ok = parse_int(v, 2, 1024, &o->rows);
    } else if (strcmp(a, "--cols") == 0) {
      ok = parse_int(v, 2, 2048, &o->cols);
    } else if (strcmp(a, "--resend-after") == 0) {
      ok = parse_seconds(v, &o->resend_after_s);
    } else if (strcmp(a, "--timeout") == 0) {
      ok = parse_seconds(v, &o->timeout_s);
    } else {
      fprintf(stderr, "robot_client: unknown option %s\n", a);
      usage(stderr);
      return 2;
    }
    if (!ok) {
      fprintf(stderr, "robot_client: bad value for %s: '%s'\n", a, v);
      return 2;
    }
    ++i;
  }
  if (o->domain < 0) {
    fprintf(stderr, "robot_client: --domain is required\n");
    usage(stderr);
    return 2;
  }
  return 0;
}

/* ---- geometry ---------------------------------------------------------------------------- */

typedef struct Rigid {
  double R[3][3];
  double t[3];
} Rigid;

/* T_target_source from a translation and a turn by `angle` about the unit `axis`: the wire
 * pose (unit quaternion x, y, z, w) and the same transform as a matrix. */
static void axis_angle_pose(const double t[3], const double axis[3], double angle, Rigid* T,
                            comap_msg_Pose* wire) {
  const double h = sin(angle / 2);
  const double x = axis[0] * h, y = axis[1] * h, z = axis[2] * h, w = cos(angle / 2);
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  memcpy(T->R, R, sizeof R);
  for (int i = 0; i < 3; ++i) T->t[i] = wire->translation[i] = t[i];
  wire->rotation_xyzw[0] = x;
  wire->rotation_xyzw[1] = y;
  wire->rotation_xyzw[2] = z;
  wire->rotation_xyzw[3] = w;
}

static void compose(const Rigid* a, const Rigid* b, Rigid* out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out->R[i][j] = 0;
      for (int k = 0; k < 3; ++k) out->R[i][j] += a->R[i][k] * b->R[k][j];
    }
    out->t[i] = a->t[i];
    for (int k = 0; k < 3; ++k) out->t[i] += a->R[i][k] * b->t[k];
  }
}

/* Distance from p along unit d to the room's boundary, 0 through the window; *surface tells
 * which boundary (0 floor, 1 ceiling, 2 wall). */
static double room_range(const double p[3], const double d[3], int* surface) {
  double best = INFINITY;
  int axis = -1;
  double wall = 0;
  for (int a = 0; a < 3; ++a) {
    if (fabs(d[a]) < 1e-12) continue;
    const double target = d[a] > 0 ? kRoom[a] : 0.0;
    const double s = (target - p[a]) / d[a];
    if (s > 0 && s < best) {
      best = s;
      axis = a;
      wall = target;
    }
  }
  if (axis < 0) return 0.0;
  *surface = axis == 2 ? (wall > 0 ? 1 : 0) : 2;
  if (axis == 0 && wall > 0) {
    const double y = p[1] + best * d[1], z = p[2] + best * d[2];
    if (y > kWindowY[0] && y < kWindowY[1] && z > kWindowZ[0] && z < kWindowZ[1]) return 0.0;
  }
  return best;
}

/* ---- the scans ---------------------------------------------------------------------------- */

typedef struct Pending {
  comap_msg_Scan scan;
  bool expect_reject;
  bool done;
  int status; /* the final AckStatus, -1 before */
  dds_time_t sent_at;
  int sends;
  long returns; /* ranges > 0 */
} Pending;

static void robot_pose(int k, Rigid* T, comap_msg_Pose* wire) {
  /* A path through the room's middle; the scanner keeps at least 1 m from every wall. */
  static const double up[3] = {0, 0, 1};
  const double t[3] = {2.0 + 0.6 * k, 2.5 + 0.2 * k, 0.0};
  axis_angle_pose(t, up, 0.35 * k, T, wire);
}

static void fill_scan(const Options* o, int k, uint32_t seq, bool non_rigid, Pending* p) {
  comap_msg_Scan* s = &p->scan;
  memset(p, 0, sizeof *p);
  snprintf(s->robot_id, sizeof s->robot_id, "%s", o->robot);
  s->seq = seq;
  s->stamp = dds_time();

  Rigid world_robot, robot_sensor, world_sensor;
  robot_pose(k, &world_robot, &s->T_world_robot);
  /* The mount: 0.6 m up, 0.1 m forward, the sensor's x axis (the turning axis) turned from
   * the robot's x to its z (a quarter turn about -y). */
  static const double mount_t[3] = {0.1, 0.0, 0.6}, minus_y[3] = {0, -1, 0};
  axis_angle_pose(mount_t, minus_y, kPi / 2, &robot_sensor, &s->T_robot_sensor);
  compose(&world_robot, &robot_sensor, &world_sensor);
  if (non_rigid) {
    /* Not a rotation: a quaternion of norm 1.2 (the contract refuses, never repairs, it). */
    for (int i = 0; i < 4; ++i) s->T_world_robot.rotation_xyzw[i] *= 1.2;
    s->T_world_robot.rotation_xyzw[0] = 0.3;
  }

  /* Covariance of (x, y, z, roll, pitch, yaw) of T_world_robot, m^2 and rad^2: integrated
   * odometry, growing from scan to scan (1 cm and 0.2 deg more per scan). */
  const double deg = kPi / 180.0;
  const double sigma[6] = {0.01 + 0.01 * k, 0.01 + 0.01 * k, 0.005,
                           0.2 * deg,       0.2 * deg,       (0.5 + 0.2 * k) * deg};
  for (int i = 0; i < 6; ++i) s->pose_covariance[i * 6 + i] = sigma[i] * sigma[i];

  const uint32_t rows = (uint32_t)o->rows, cols = (uint32_t)o->cols, n = rows * cols;
  comap_msg_RangeImage* im = &s->image;
  im->rows = (uint16_t)rows;
  im->cols = (uint16_t)cols;
  im->beam_angles._buffer = calloc(cols, sizeof(float));
  im->row_angles._buffer = calloc(rows, sizeof(float));
  im->ranges_mm._buffer = calloc(n, sizeof(uint16_t));
  im->intensities._buffer = calloc(n, sizeof(uint8_t));
  if (!im->beam_angles._buffer || !im->row_angles._buffer || !im->ranges_mm._buffer ||
      !im->intensities._buffer) {
    fprintf(stderr, "robot_client: out of memory\n");
    exit(1);
  }
  im->beam_angles._length = im->beam_angles._maximum = cols;
  im->row_angles._length = im->row_angles._maximum = rows;
  im->ranges_mm._length = im->ranges_mm._maximum = n;
  im->intensities._length = im->intensities._maximum = n;
  /* A full-circle fan symmetric about the axis (theta_c = -theta_{cols-1-c}), turned through
   * half a revolution: every direction once. */
  for (uint32_t c = 0; c < cols; ++c)
    im->beam_angles._buffer[c] = (float)(-kPi + (c + 0.5) * 2 * kPi / cols);
  for (uint32_t r = 0; r < rows; ++r) im->row_angles._buffer[r] = (float)(kPi * r / rows);

  for (uint32_t r = 0; r < rows; ++r) {
    const double phi = im->row_angles._buffer[r];
    for (uint32_t c = 0; c < cols; ++c) {
      const double theta = im->beam_angles._buffer[c];
      const double ds[3] = {cos(theta), sin(theta) * cos(phi), sin(theta) * sin(phi)};
      double dw[3];
      for (int i = 0; i < 3; ++i)
        dw[i] = world_sensor.R[i][0] * ds[0] + world_sensor.R[i][1] * ds[1] +
                world_sensor.R[i][2] * ds[2];
      int surface = 0;
      const double range = room_range(world_sensor.t, dw, &surface);
      const size_t at = (size_t)r * cols + c;
      if (range <= 0.0 || range > 60.0) continue; /* no return */
      im->ranges_mm._buffer[at] = (uint16_t)lround(range * 1000.0);
      ++p->returns;
      /* Brighter when closer; the ceiling is white, the floor dark. */
      const double albedo = surface == 1 ? 0.9 : surface == 0 ? 0.35 : 0.6;
      const double v = 255.0 * albedo / (1.0 + 0.05 * range);
      im->intensities._buffer[at] = (uint8_t)lround(v);
    }
  }
  /* No features, no colours, no mesh recipe (all zero = no mesh). */
  p->expect_reject = non_rigid;
  p->done = false;
  p->status = -1;
  p->sent_at = 0;
  p->sends = 0;
}

static void free_scan(Pending* p) {
  free(p->scan.image.beam_angles._buffer);
  free(p->scan.image.row_angles._buffer);
  free(p->scan.image.ranges_mm._buffer);
  free(p->scan.image.intensities._buffer);
}

static const char* status_name(int s) {
  switch (s) {
    case comap_msg_ACK_STORED:
      return "ACK_STORED";
    case comap_msg_ACK_DUPLICATE:
      return "ACK_DUPLICATE";
    case comap_msg_ACK_REJECTED:
      return "ACK_REJECTED";
    default:
      return "?";
  }
}

/* ---- DDS ---------------------------------------------------------------------------------- */

static void check(dds_entity_t e, const char* what) {
  if (e < 0) {
    fprintf(stderr, "robot_client: %s: %s\n", what, dds_strretcode(e));
    exit(1);
  }
}

int main(int argc, char** argv) {
  Options o;
  const int bad = parse_options(argc, argv, &o);
  if (bad) return bad;

  const dds_entity_t domain = dds_create_domain((dds_domainid_t)o.domain, o.config);
  check(domain, "dds_create_domain");
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)o.domain, NULL, NULL);
  check(participant, "dds_create_participant");

  const dds_entity_t scan_topic =
      dds_create_topic(participant, &comap_msg_Scan_desc, "comap/scan", NULL, NULL);
  check(scan_topic, "topic comap/scan");
  const dds_entity_t ack_topic =
      dds_create_topic(participant, &comap_msg_ScanAck_desc, "comap/scan_ack", NULL, NULL);
  check(ack_topic, "topic comap/scan_ack");
  const dds_entity_t status_topic =
      dds_create_topic(participant, &comap_msg_SlaveStatus_desc, "comap/status", NULL, NULL);
  check(status_topic, "topic comap/status");

  /* Scans and heartbeats in the robot's own partition "robot.<id>" (or the default one). */
  char partition[64];
  if (o.partition)
    snprintf(partition, sizeof partition, "%s", o.partition);
  else
    snprintf(partition, sizeof partition, "robot.%s", o.robot);
  dds_qos_t* pq = dds_create_qos();
  if (!o.default_partition) dds_qset_partition1(pq, partition);
  const dds_entity_t publisher = dds_create_publisher(participant, pq, NULL);
  dds_delete_qos(pq);
  check(publisher, "dds_create_publisher");

  /* The acknowledgement reader first (in the same participant as the scan writer: the master
   * addresses acks to the scan writer's participant), in the default partition. */
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  const dds_entity_t ack_reader = dds_create_reader(participant, ack_topic, q, NULL);
  check(ack_reader, "reader comap/scan_ack");
  dds_delete_qos(q);

  /* comap/scan, as the contract's topic table gives the slave's writer. */
  q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_destination_order(q, DDS_DESTINATIONORDER_BY_SOURCE_TIMESTAMP);
  dds_qset_resource_limits(q, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  const dds_entity_t scan_writer = dds_create_writer(publisher, scan_topic, q, NULL);
  check(scan_writer, "writer comap/scan");
  dds_delete_qos(q);

  /* comap/status: best-effort, keep-last 1, automatic liveliness with a 3 s lease. */
  q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(3));
  const dds_entity_t status_writer = dds_create_writer(publisher, status_topic, q, NULL);
  check(status_writer, "writer comap/status");
  dds_delete_qos(q);

  const int total = o.scans + (o.reject_one ? 1 : 0);
  Pending* pending = calloc((size_t)total, sizeof *pending);
  if (!pending) return 1;
  for (int k = 0; k < total; ++k)
    fill_scan(&o, k, (uint32_t)(o.first_seq + k), o.reject_one && k == total - 1, &pending[k]);

  const dds_time_t start = dds_time();
  const dds_time_t deadline = start + (dds_time_t)(o.timeout_s * 1e9);
  const dds_duration_t resend_after = (dds_duration_t)(o.resend_after_s * 1e9);

  /* Wait for the master's scan reader (a transient-local writer would keep the scans for a
   * late master anyway; waiting keeps the first resend timer honest). */
  dds_publication_matched_status_t matched = {0};
  while (!o.no_wait && dds_time() < deadline) {
    dds_get_publication_matched_status(scan_writer, &matched);
    if (matched.current_count > 0) break;
    dds_sleepfor(DDS_MSECS(20));
  }
  if (!o.no_wait && matched.current_count == 0) {
    fprintf(stderr, "robot_client: no reader of comap/scan matched within %.0f s\n", o.timeout_s);
    return 1;
  }
  printf("%s after %.2f s, publishing in %s\n",
         o.no_wait ? "not waiting for a comap/scan reader" : "matched a comap/scan reader",
         (dds_time() - start) / 1e9, o.default_partition ? "the default partition" : partition);
  fflush(stdout);

  long returns = 0; /* of the stored scans */
  int done = 0, stored = 0, duplicate = 0, rejected = 0, resent = 0, heartbeats = 0;
  int unexpected = 0;
  uint32_t sent = 0;
  dds_time_t next_heartbeat = 0;
  int next_to_send = 0;
  while (done < total && dds_time() < deadline) {
    const dds_time_t now = dds_time();
    /* One new scan every 100 ms (a scanner's pace, compressed), resends when due. */
    if (next_to_send < total &&
        (next_to_send == 0 || now - pending[next_to_send - 1].sent_at > DDS_MSECS(100))) {
      Pending* p = &pending[next_to_send++];
      const dds_return_t rc = dds_write(scan_writer, &p->scan);
      if (rc != DDS_RETCODE_OK)
        fprintf(stderr, "robot_client: write seq %" PRIu32 ": %s\n", p->scan.seq,
                dds_strretcode(rc));
      p->sent_at = now;
      p->sends = 1;
      ++sent;
    }
    for (int k = 0; k < next_to_send; ++k) {
      Pending* p = &pending[k];
      if (p->done || now - p->sent_at < resend_after) continue;
      const dds_return_t rc = dds_write(scan_writer, &p->scan);
      if (rc != DDS_RETCODE_OK)
        fprintf(stderr, "robot_client: resend seq %" PRIu32 ": %s\n", p->scan.seq,
                dds_strretcode(rc));
      printf("resend seq=%" PRIu32 " (no acknowledgement within %.1f s)\n", p->scan.seq,
             o.resend_after_s);
      p->sent_at = now;
      ++p->sends;
      ++resent;
    }
    if (now >= next_heartbeat) {
      comap_msg_SlaveStatus hb;
      memset(&hb, 0, sizeof hb);
      snprintf(hb.robot_id, sizeof hb.robot_id, "%s", o.robot);
      hb.stamp = now;
      const int k = next_to_send > 0 ? next_to_send - 1 : 0;
      Rigid unused;
      robot_pose(k, &unused, &hb.T_world_robot);
      hb.state = done == total ? comap_msg_SLAVE_DONE : comap_msg_SLAVE_SCANNING;
      hb.battery = 0.9f;
      hb.task_id = 0;
      hb.scans_sent = sent;
      hb.scans_pending = (uint32_t)(next_to_send - done);
      if (dds_write(status_writer, &hb) == DDS_RETCODE_OK) ++heartbeats;
      next_heartbeat = now + DDS_SECS(1);
    }

    /* Acknowledgements: keyed by robot only, so take every sample and keep ours. */
    void* samples[16] = {0};
    dds_sample_info_t infos[16];
    const int n = dds_take(ack_reader, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const comap_msg_ScanAck* a = samples[i];
      if (strcmp(a->robot_id, o.robot) != 0) continue;
      Pending* p = NULL;
      for (int k = 0; k < total; ++k)
        if (pending[k].scan.seq == a->seq) p = &pending[k];
      if (p == NULL) {
        printf("ack for a seq never sent: %" PRIu32 "\n", a->seq);
        continue;
      }
      printf("ack seq=%" PRIu32 " status=%s%s%s\n", a->seq, status_name((int)a->status),
             a->reason[0] ? " reason=" : "", a->reason);
      if (p->done) continue; /* a second ack of a resent copy */
      p->done = true;
      p->status = (int)a->status;
      ++done;
      switch (a->status) {
        case comap_msg_ACK_STORED:
          ++stored;
          returns += p->returns;
          break;
        case comap_msg_ACK_DUPLICATE:
          ++duplicate;
          break;
        default:
          ++rejected;
          break;
      }
      const bool as_expected = p->expect_reject ? a->status == comap_msg_ACK_REJECTED
                                                : a->status != comap_msg_ACK_REJECTED;
      if (!as_expected) ++unexpected;
      /* Acknowledged (any status): the instance leaves the writer's transient-local history. */
      dds_unregister_instance(scan_writer, &p->scan);
    }
    if (n > 0) dds_return_loan(ack_reader, samples, n);
    fflush(stdout);
    if (n <= 0) dds_sleepfor(DDS_MSECS(10));
  }

  /* A last heartbeat saying we are done. */
  {
    comap_msg_SlaveStatus hb;
    memset(&hb, 0, sizeof hb);
    snprintf(hb.robot_id, sizeof hb.robot_id, "%s", o.robot);
    hb.stamp = dds_time();
    Rigid unused;
    robot_pose(total > 0 ? total - 1 : 0, &unused, &hb.T_world_robot);
    hb.state = comap_msg_SLAVE_DONE;
    hb.battery = 0.9f;
    hb.scans_sent = sent;
    hb.scans_pending = (uint32_t)(total - done);
    if (dds_write(status_writer, &hb) == DDS_RETCODE_OK) ++heartbeats;
  }

  const int missing = total - done;
  const bool ok = missing == 0 && unexpected == 0 && stored == o.scans;
  printf(
      "{\"robot\": \"%s\", \"scans\": %d, \"points_per_scan\": %d, \"returns\": %ld, \"stored\": "
      "%d, "
      "\"duplicate\": %d, \"rejected\": %d, \"unexpected\": %d, \"unacknowledged\": %d, "
      "\"resent\": %d, \"heartbeats\": %d, \"seconds\": %.2f, \"ok\": %s}\n",
      o.robot, o.scans, o.rows * o.cols, returns, stored, duplicate, rejected, unexpected, missing,
      resent, heartbeats, (dds_time() - start) / 1e9, ok ? "true" : "false");
  fflush(stdout);
  for (int k = 0; k < total; ++k) free_scan(&pending[k]);
  free(pending);
  dds_delete(domain);
  return ok ? 0 : 1;
}
