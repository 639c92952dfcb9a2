<?xml version="1.0" encoding="UTF-8" ?>
<!-- An example of dds.profiles_file: Fast DDS XML profiles merged over murmur's QoS.
     Use:  build/bin/murmur_launch --set dds.profiles_file=deploy/dds/profiles_example.xml
     Each profile sets only what it names; everything else stays murmur's (transports, initial
     peers, the TEAM flow controller, data sharing off and asynchronous publishing on TEAM).
     Names murmur reads: murmur.sim.participant, murmur.team.participant and
     murmur.<topic>.writer / .reader, <topic> one of clock, ack, depth_frame, trajectory_cmd,
     map_delta, view_delta, point_delta, telemetry. Any other profile name is an error. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- TEAM discovery on a thin radio: a longer lease, fewer announcements. -->
    <participant profile_name="murmur.team.participant">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>12</sec></leaseDuration>
            <leaseAnnouncement><sec>4</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <!-- Map deltas: a deeper writer history, heartbeats every 200 ms. -->
    <data_writer profile_name="murmur.map_delta.writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>512</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>2048</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>512</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><nanosec>200000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
