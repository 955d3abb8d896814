<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant profile: UDPv4 on the loopback interface only, no shared memory, no
  multicast. Discovery goes to the well-known unicast ports of 127.0.0.1 for participant ids
  0..31, like ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, but without the shared-memory transport
  that LOCALHOST adds: Fast DDS's shared memory does not always recover from a process that dies
  uncleanly (SIGKILL, a crash), and a process started after such deaths can be left hearing
  nothing (docs/ROS.md, "Transports and crashed nodes").

  Use: FASTRTPS_DEFAULT_PROFILES_FILE=<this file> ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT
  (SYSTEM_DEFAULT: rmw_fastrtps_cpp takes the transports from this profile instead of its own).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="udp_loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
