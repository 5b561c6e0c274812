/* A client of the Delta services written with Eclipse Cyclone DDS from idl/ and docs/dds.md
 * ("The wire contract") alone: it asks the kinematics service for the IK of one point and the
 * planner for a small plan of the paper's task, and checks both replies.
 *
 *   cyclone_client DOMAIN     exit 0 both answered correctly, 1 a wrong answer, 3 no answer
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>

#include "Kinematics.h"
#include "Plan.h"
#include "dds/dds.h"

#define DEG (3.14159265358979323846 / 180.0)

static char client_id[128];

/* "<label>#<24 hex: our participant's GUID prefix>#<32 hex: random>" (the binding rule). */
static void make_client_id(dds_entity_t participant) {
  dds_guid_t guid;
  if (dds_get_guid(participant, &guid) != DDS_RETCODE_OK) {
    fprintf(stderr, "cyclone_client: dds_get_guid failed\n");
    exit(3);
  }
  unsigned char rnd[16];
  if (getrandom(rnd, sizeof rnd, 0) != (ssize_t)sizeof rnd) exit(3);
  char* p = client_id + sprintf(client_id, "cyclone#");
  for (int i = 0; i < 12; ++i) p += sprintf(p, "%02x", guid.v[i]);
  *p++ = '#';
  for (int i = 0; i < 16; ++i) p += sprintf(p, "%02x", rnd[i]);
}

/* Request writer: reliable, keep-all, volatile. Reply reader: reliable, transient-local,
 * keep-last 32. Plain CDR (XCDR1): the types are @final. */
static dds_qos_t* request_qos(void) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}
static dds_qos_t* reply_qos(void) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 32);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
  return q;
}

/* Waits until the request writer has a matched reader and the reply reader a matched writer.
 * (A stricter client also checks that both belong to one participant: docs/dds.md.) */
static int wait_matched(dds_entity_t writer, dds_entity_t reader, double seconds) {
  for (int i = 0; i < (int)(seconds * 50); ++i) {
    dds_publication_matched_status_t pm;
    dds_subscription_matched_status_t sm;
    dds_get_publication_matched_status(writer, &pm);
    dds_get_subscription_matched_status(reader, &sm);
    if (pm.current_count > 0 && sm.current_count > 0) return 1;
    dds_sleepfor(DDS_MSECS(20));
  }
  return 0;
}

/* Takes replies until one carries our client id and request id (others are other clients'). */
static int take_reply(dds_entity_t reader, uint64_t request_id, void* sample, size_t header_offset,
                      double seconds) {
  void* samples[1] = {sample};
  dds_sample_info_t info;
  for (int i = 0; i < (int)(seconds * 100); ++i) {
    while (dds_take(reader, samples, &info, 1, 1) > 0) {
      const delta_idl_ReplyHeader* h =
          (const delta_idl_ReplyHeader*)((const char*)sample + header_offset);
      if (info.valid_data && strcmp(h->request.client_id, client_id) == 0 &&
          h->request.request_id == request_id)
        return 1;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  return 0;
}

static delta_idl_Geometry geometry(void) {
  delta_idl_Geometry g = {0.200, 0.050, 0.500, 1.000};
  return g;
}

static int ask_ik(dds_entity_t participant) {
  dds_entity_t req_topic = dds_create_topic(participant, &delta_idl_KinematicsRequest_desc,
                                            "delta/kinematics/request", NULL, NULL);
  dds_entity_t rep_topic = dds_create_topic(participant, &delta_idl_KinematicsReply_desc,
                                            "delta/kinematics/reply", NULL, NULL);
  dds_qos_t *wq = request_qos(), *rq = reply_qos();
  dds_entity_t writer = dds_create_writer(participant, req_topic, wq, NULL);
  dds_entity_t reader = dds_create_reader(participant, rep_topic, rq, NULL);
  dds_delete_qos(wq);
  dds_delete_qos(rq);
  if (writer < 0 || reader < 0) return 3;
  if (!wait_matched(writer, reader, 30)) {
    fprintf(stderr, "cyclone_client: no kinematics service matched\n");
    return 3;
  }
  delta_idl_Vector3 point = {0.0, 0.0, -0.8};
  delta_idl_KinematicsRequest req;
  memset(&req, 0, sizeof req);
  snprintf(req.header.client_id, sizeof req.header.client_id, "%s", client_id);
  req.header.request_id = 1;
  req.op = delta_idl_KINEMATICS_IK;
  req.geometry = geometry();
  req.inputs._length = req.inputs._maximum = 1;
  req.inputs._buffer = &point;
  req.trajectory.key_points_m._buffer = NULL;
  req.trajectory.intervals_s._buffer = NULL;
  if (dds_write(writer, &req) != DDS_RETCODE_OK) return 3;
  delta_idl_KinematicsReply* rep = delta_idl_KinematicsReply__alloc();
  if (!take_reply(reader, 1, rep, offsetof(delta_idl_KinematicsReply, header), 30)) {
    fprintf(stderr, "cyclone_client: no IK reply\n");
    return 3;
  }
  int rc = 0;
  if (rep->header.status != delta_idl_STATUS_OK || rep->results._length != 1) {
    fprintf(stderr, "cyclone_client: IK status %d: %s\n", (int)rep->header.status,
            rep->header.message);
    rc = 1;
  } else {
    const delta_idl_Vector3* q = &rep->results._buffer[0].value;
    printf("cyclone_client: IK of (0, 0, -0.8) m = (%.6f, %.6f, %.6f) deg\n", q->x / DEG,
           q->y / DEG, q->z / DEG);
    /* The symmetric point below the centre: three equal joint angles. */
    if (!(fabs(q->x - q->y) < 1e-9 && fabs(q->y - q->z) < 1e-9 && isfinite(q->x))) rc = 1;
  }
  delta_idl_KinematicsReply_free(rep, DDS_FREE_ALL);
  return rc;
}

static int ask_plan(dds_entity_t participant) {
  dds_entity_t req_topic =
      dds_create_topic(participant, &delta_idl_PlanRequest_desc, "delta/plan/request", NULL, NULL);
  dds_entity_t rep_topic =
      dds_create_topic(participant, &delta_idl_PlanReply_desc, "delta/plan/reply", NULL, NULL);
  dds_qos_t *wq = request_qos(), *rq = reply_qos();
  dds_entity_t writer = dds_create_writer(participant, req_topic, wq, NULL);
  dds_entity_t reader = dds_create_reader(participant, rep_topic, rq, NULL);
  dds_delete_qos(wq);
  dds_delete_qos(rq);
  if (writer < 0 || reader < 0) return 3;
  if (!wait_matched(writer, reader, 30)) {
    fprintf(stderr, "cyclone_client: no planner service matched\n");
    return 3;
  }
  /* The paper's task (deploy/config/paper.yaml) with a small budget. */
  delta_idl_Vector3 points[6] = {{-0.02, 0.30, -1.25},  {-0.02, 0.30, -1.20},
                                 {-0.02, 0.12, -1.15},  {-0.02, -0.12, -1.15},
                                 {-0.02, -0.30, -1.20}, {-0.02, -0.30, -1.25}};
  delta_idl_PlanRequest req;
  memset(&req, 0, sizeof req);
  snprintf(req.header.client_id, sizeof req.header.client_id, "%s", client_id);
  req.header.request_id = 2;
  req.task.geometry = geometry();
  req.task.key_points_m._length = req.task.key_points_m._maximum = 6;
  req.task.key_points_m._buffer = points;
  delta_idl_Vector3 v = {600 * DEG, 600 * DEG, 600 * DEG}, a = {2000 * DEG, 2000 * DEG, 2000 * DEG},
                    j = {15000 * DEG, 15000 * DEG, 15000 * DEG}, box = {0.0, 0.05, 0.05};
  req.task.limits.velocity_rad_s = v;
  req.task.limits.acceleration_rad_s2 = a;
  req.task.limits.jerk_rad_s3 = j;
  req.task.offset_box_m = box;
  req.task.interval_min_factor = 0.3;
  req.task.interval_max_factor = 2.0;
  snprintf(req.task.objective.mode, sizeof req.task.objective.mode, "%s", "weighted");
  req.task.objective.time_weight = 0.5;
  req.task.objective.jerk_weight = 0.5;
  req.task.objective.max_duration_s = 0.0;
  snprintf(req.task.optimizer.algorithm, sizeof req.task.optimizer.algorithm, "%s", "iboa");
  req.task.optimizer.population = 10;
  req.task.optimizer.iterations = 5;
  req.task.optimizer.seed = 1;
  req.task.optimizer.fractional_order = -1.0;
  req.task.optimizer.chaotic_init = true;
  req.task.optimizer.fractional_memory = true;
  req.task.optimizer.secondary_search = true;
  req.task.optimizer.paper_memory = false;
  req.task.grid_per_span = 8;
  req.task.dense_step_s = 1e-4;
  req.task.grid_margin = 0.001;
  req.islands.islands = 1;
  req.islands.migration_interval = 5;
  req.islands.max_workers = 0;
  req.time_limit_s = 0.0;
  if (dds_write(writer, &req) != DDS_RETCODE_OK) return 3;
  delta_idl_PlanReply* rep = delta_idl_PlanReply__alloc();
  if (!take_reply(reader, 2, rep, offsetof(delta_idl_PlanReply, header), 120)) {
    fprintf(stderr, "cyclone_client: no plan reply\n");
    return 3;
  }
  int rc = 0;
  if (rep->header.status != delta_idl_STATUS_OK || !rep->feasible || !rep->verification.performed ||
      !rep->verification.feasible) {
    fprintf(stderr, "cyclone_client: plan status %d: %s\n", (int)rep->header.status,
            rep->header.message);
    rc = 1;
  } else {
    printf("cyclone_client: plan ok, %u key points, verified by the kinematics service\n",
           (unsigned)rep->trajectory.key_points_m._length);
  }
  delta_idl_PlanReply_free(rep, DDS_FREE_ALL);
  return rc;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: cyclone_client DOMAIN\n");
    return 2;
  }
  const int domain = atoi(argv[1]);
  dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_client: cannot create a participant on domain %d: %s\n", domain,
            dds_strretcode(participant));
    return 3;
  }
  make_client_id(participant);
  int rc = ask_ik(participant);
  if (rc == 0) rc = ask_plan(participant);
  dds_delete(participant);
  return rc;
}
