<?xml version="1.0" encoding="UTF-8"?>
<!--
  QoS profiles of the Delta planning system (Fast DDS 2.9 XML). delta::dds loads this file unless
  FASTRTPS_DEFAULT_PROFILES_FILE (or DELTA_QOS_FILE) already provides the "delta.*" profiles.
  Participant profile is chosen with DELTA_DDS_PROFILE (default "delta.participant").
  Topic -> profile mapping: common/dds/topics.hpp and docs/dds.md.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>delta_udpv4</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Default: built-in transports (shared memory on one host, UDP otherwise), simple discovery.
         Short lease so a killed process is noticed within ~2 s (Fast DDS notes in docs/dds.md). -->
    <participant profile_name="delta.participant">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- UDPv4 only (no shared memory): several hosts, network namespaces. Combine with
         ROS_DISCOVERY_SERVER=<ip>:11811 to use a discovery server instead of multicast. -->
    <participant profile_name="delta.participant.udp">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>delta_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Requests: reliable, keep all; clients wait for the service to match before sending. -->
    <data_writer profile_name="delta.request">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="delta.request">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
    </data_reader>

    <!-- Requests whose size must stay bounded (ExecuteRequest): payloads preallocated at the
         type's maximum size (sequences counted at their bound), so a larger sample is dropped
         by Fast DDS before any memory is allocated for it. -->
    <data_reader profile_name="delta.request.bounded">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!-- Replies: reliable + transient local, so a reply written before the client's reader has
         matched is still delivered (Fast DDS notes in docs/dds.md, request/reply). -->
    <data_writer profile_name="delta.reply">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="delta.reply">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Small request/reply on the latency path (kinematics): synchronous writes. -->
    <data_writer profile_name="delta.request.fast">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
      </topic>
    </data_writer>
    <data_writer profile_name="delta.reply.fast">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
    </data_writer>

    <!-- Progress, setpoints and joint state: best effort, keep last 1 (only the newest matters). -->
    <data_writer profile_name="delta.stream">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_writer>
    <data_reader profile_name="delta.stream">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
    </data_reader>

    <!-- Worker status: MANUAL_BY_TOPIC liveliness (asserted by the worker, Fast DDS notes in docs/dds.md #4373)
         with a 1 s lease, and a 1 s deadline per instance; transient local keeps the latest. -->
    <data_writer profile_name="delta.worker_status">
      <qos>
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
    </data_writer>
    <data_reader profile_name="delta.worker_status">
      <qos>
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
      </topic>
    </data_reader>
  </profiles>
</dds>
