/* cyclone_pose_reader: a PoseMeasurement reader of another DDS vendor, Eclipse Cyclone DDS 0.10, its type code
 * generated from idl/softloop.idl by Cyclone's own IDL compiler (idlc). Reads softloop/PoseMeasurement
 * (reliable, transient local, keep all, partition "*") on a domain and prints every sample as
 * "seq sample_time_ns delivery_time_ns x y z robot_id" with 17 significant digits, until COUNT samples or TIMEOUT s.
 * Exit 0 when COUNT samples arrived, 1 otherwise.
 * usage: cyclone_pose_reader DOMAIN COUNT TIMEOUT_S */
#include <stdio.h>
#include <stdlib.h>

#include "dds/dds.h"
#include "softloop.h"

#define MAX_SAMPLES 16

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN COUNT TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)atoi(argv[1]);
  const long count = atol(argv[2]);
  const double timeout_s = atof(argv[3]);
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  dds_entity_t topic =
      dds_create_topic(participant, &softloop_msg_PoseMeasurement_desc, "softloop/PoseMeasurement", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_partition1(qos, "*"); /* every robot's partition ("softloop.robot.ID", dds/robot_filter.hpp) */
  dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (topic < 0 || reader < 0) {
    fprintf(stderr, "cannot create the topic or reader\n");
    return 2;
  }
  void* samples[MAX_SAMPLES];
  dds_sample_info_t infos[MAX_SAMPLES];
  for (int i = 0; i < MAX_SAMPLES; ++i) samples[i] = softloop_msg_PoseMeasurement__alloc();
  long received = 0;
  const dds_time_t end = dds_time() + (dds_time_t)(timeout_s * 1e9);
  while (received < count && dds_time() < end) {
    const dds_return_t n = dds_take(reader, samples, infos, MAX_SAMPLES, MAX_SAMPLES);
    if (n < 0) {
      fprintf(stderr, "dds_take: %s\n", dds_strretcode(-n));
      break;
    }
    for (int i = 0; i < n && received < count; ++i) {
      if (!infos[i].valid_data) continue;
      const softloop_msg_PoseMeasurement* m = samples[i];
      printf("%llu %lld %lld %.17g %.17g %.17g %s\n", (unsigned long long)m->seq, (long long)m->sample_time_ns,
             (long long)m->delivery_time_ns, m->position[0], m->position[1], m->position[2], m->robot_id);
      ++received;
    }
    fflush(stdout);
    if (n == 0) dds_sleepfor(DDS_MSECS(5));
  }
  for (int i = 0; i < MAX_SAMPLES; ++i) softloop_msg_PoseMeasurement_free(samples[i], DDS_FREE_ALL);
  dds_delete(participant);
  fprintf(stderr, "cyclone_pose_reader: %ld of %ld samples\n", received, count);
  return received >= count ? 0 : 1;
}
