<?xml version="1.0" encoding="UTF-8"?>
<!--
  QoS profiles of the Delta planning system (Fast DDS 2.9 XML). delta::dds loads this file unless
  FASTRTPS_DEFAULT_PROFILES_FILE (or DELTA_QOS_FILE) already provides the "delta.*" profiles.
  Participant profile is chosen with DELTA_DDS_PROFILE (default "delta.participant").
  Topic -> profile mapping: common/dds/topics.hpp and docs/dds.md.

  Every reader preallocates its payloads at its type's maximum serialized size (every sequence and
  string of idl/ is bounded), so Fast DDS drops a larger sample before any memory is allocated
  for it; allocated_samples 1: payloads are allocated as samples arrive, not 100 at the start.
  Writers allocate each payload at its sample's own size (DYNAMIC_REUSABLE): for a bounded type
  Fast DDS 2.9.1 would otherwise preallocate 100 payloads of the maximum size per writer.
  Data sharing is OFF on every endpoint: with bounded types Fast DDS 2.9.1 would turn it on by
  itself, and a reader in another network namespace than its writer cannot share its memory
  (docs/dds.md, "Sizes").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>delta_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>delta_udpv4_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>delta_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Default: UDPv4 only, simple discovery (multicast), on one host and on several.
         Not shared memory: in Fast DDS 2.9.1 a process killed while it holds the lock of a
         shared-memory port (its own, while it pops a message, or a peer's, while it pushes one)
         leaves a process-shared mutex locked for good; every sender to that port then waits in a
         timed lock on each message, and the writer's send path and the events thread stall with it
         for seconds: a planner whose worker was SIGKILLed lost its clients and its kinematics
         service (docs/dds.md, "Transports"). A UDP datagram to a dead process costs nothing.
         Short lease so a killed process is noticed within ~2 s (docs/dds.md). Announcements every
         0.1 s: a new client often misses a quick service's immediate answer to its first
         announcement and finds it only at the service's next periodic one, so the period bounds
         a client's cold start (docs/dds.md, "Cold start"). -->
    <participant profile_name="delta.participant">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>100000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>delta_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- UDPv4 only, as the default profile; scripts for several hosts and network namespaces name
         it explicitly. Combine with ROS_DISCOVERY_SERVER=<ip>:11811 to use a discovery server
         instead of multicast. -->
    <participant profile_name="delta.participant.udp">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>100000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>delta_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Shared memory only: every process of the system on one host (a cell controller with its
         services), the latency floor (docs/dds.md, "Latency"). Opt-in: a process killed at the
         wrong moment stalls its peers for seconds (see delta.participant). With the built-in transports Fast
         DDS 2.9.1 also announces UDP locators, and a best-effort sample then goes out on both
         transports, waking two receive threads; one local transport avoids that. Short-lived
         clients must not use it (see delta.participant.client). -->
    <participant profile_name="delta.participant.shm">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>100000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>delta_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Short-lived clients (deltactl and any process that lives for one call): UDPv4 only.
         Fast DDS 2.9.1's shared-memory ports are not safe under client churn: every process
         starts its participant ids at 0 and takes the first free port, so concurrent short-lived
         clients keep taking the same few ports, and the port lock files are released by name
         (unlock, close, then unlink), which races with the next process's zombie check. The
         loser's port segment is unlinked while the services still map it, and the services keep
         writing into the dead segment (docs/dds.md, "Client churn"). UDP ports are taken with
         bind(), atomically, and the services keep no per-client state in /dev/shm.
         Lease 30 s, longer than a call: Fast DDS 2.9.1 aborts (a failed assertion in
         PDP::check_remote_participant_liveliness) when a remote participant's lease timer fires
         while that participant is being removed, and a short-lived client's lease timer never
         fires in the services if the client exits before its first lease ends (docs/dds.md,
         "Client churn"). A client's death is seen by the services at once on a clean exit, after
         30 s on a crash; services keep the 2 s lease, so clients still notice a dead service
         quickly. -->
    <participant profile_name="delta.participant.client">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>30</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>delta_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Loopback only: UDPv4 restricted to 127.0.0.1, announced as such. For a host without a
         configured network, or a client of another DDS vendor bound to loopback; every process
         of the system must then use it (a process that announces only its LAN address is not
         reachable from a loopback-only one). -->
    <participant profile_name="delta.participant.loopback">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>100000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>delta_udpv4_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Requests: reliable, keep all; clients wait for the service to match before sending.
         Request and reply writers send a heartbeat every 0.1 s while a sample is unacknowledged
         (Fast DDS's default is 3 s): a lost sample is repaired within about 0.1 s, and a reliable
         reader, which delivers in order, is not held up behind it for seconds. -->
    <data_writer profile_name="delta.request">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="delta.request">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>


    <!-- Replies: reliable + transient local, so a reply written before the client's reader has
         matched is still delivered (Fast DDS notes in docs/dds.md, request/reply). -->
    <data_writer profile_name="delta.reply">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="delta.reply">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!-- Small request/reply on the latency path (kinematics): synchronous writes. -->
    <data_writer profile_name="delta.request.fast">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_writer profile_name="delta.reply.fast">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <!-- Replies of request/reply servers (delta::dds::Server): as delta.reply / delta.reply.fast plus
         MANUAL_BY_TOPIC liveliness with a 1.5 s lease that the server asserts every 0.2 s. A client
         takes a participant for the server only while this writer is matched and alive, and ends
         a pending call with "service went away" when it loses its liveliness (a killed or cut-off
         server is noticed within about 1.5 s, without waiting for the 2 s participant lease).
         MANUAL_BY_TOPIC: Fast DDS 2.9.1 bug #4373 renews AUTOMATIC and MANUAL_BY_PARTICIPANT writers
         with any liveliness message. Readers with the default liveliness (AUTOMATIC, infinite)
         match it, so a client of any vendor needs nothing special. -->
    <data_writer profile_name="delta.service.reply">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>500000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_writer profile_name="delta.service.reply.fast">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>500000000</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <!-- The client side of the above: as delta.reply, and requesting MANUAL_BY_TOPIC liveliness
         with a 1.5 s lease. Fast DDS 2.9.1 watches a matched writer's liveliness with the reader's
         own kind and lease (StatefulReader::matched_writer_add), so a reader with the default
         infinite lease would never see the server's liveliness lost. -->
    <data_reader profile_name="delta.service.reply">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!-- The hot path of the kinematics service (delta/kinematics/hot/*): best effort both ways,
         synchronous writes, no liveliness (a best-effort writer carries none: presence is the match,
         and a dead server is seen at the 2 s participant lease). Nothing is repaired: the client
         rewrites a request (same id) when no reply came in time, and the server answers a repeat
         from its reply cache, so a retry never computes twice. Reliability costs a wake-up of the
         writer's event thread and an acknowledgement per sample (docs/dds.md, "Latency"). Readers
         keep the last 64 samples: several clients' requests may arrive while one is served. -->
    <data_writer profile_name="delta.request.hot">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="delta.request.hot">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
    <data_writer profile_name="delta.reply.hot">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="delta.reply.hot">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!-- Progress, setpoints and joint state: best effort, keep last 1 (only the newest matters). -->
    <data_writer profile_name="delta.stream">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="delta.stream">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!-- Worker status: MANUAL_BY_TOPIC liveliness (asserted by the worker, Fast DDS notes in docs/dds.md #4373)
         with a 1 s lease, and a 1 s deadline per instance; transient local keeps the latest. -->
    <data_writer profile_name="delta.worker_status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>250000000</nanosec></announcement_period>
        </liveliness>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="delta.worker_status">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <deadline><period><sec>1</sec><nanosec>0</nanosec></period></deadline>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos><allocated_samples>1</allocated_samples></resourceLimitsQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
