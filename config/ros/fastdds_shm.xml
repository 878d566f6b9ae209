<?xml version="1.0" encoding="UTF-8" ?>
<!-- trolleybot: Fast DDS participant profile for the node graph on one computer.
     A 640x480 rgb8 image is ~0.9 MB; with Fast DDS defaults it crossed processes in ~14.5 ms
     reliable and best-effort lost 60-70 % of frames on the development machine, while a
     16 MB shared-memory segment gave 3.4 ms and no loss. Used by `trolleybot ros launch`
     through FASTRTPS_DEFAULT_PROFILES_FILE (with RMW_FASTRTPS_USE_QOS_FROM_XML unset, the
     nodes' own QoS stays in force). -->
<dds>
  <profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>trolleybot_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>trolleybot_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="trolleybot_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>trolleybot_shm</transport_id>
          <transport_id>trolleybot_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
