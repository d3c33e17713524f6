<?xml version="1.0" encoding="UTF-8"?>
<!--
  bikesim DDS profiles for ONE HOST (docs/design.md §9).
  Used by default by bikesimd's pose publisher, `bikesimctl pose`, the tests, the benchmark and the demo.
  Nothing configured here can leave the machine:
  - useBuiltinTransports=false: the built-in default would bind 0.0.0.0 and multicast discovery on every interface.
  - exactly ONE transport per participant (a participant with SHM and UDP sends every sample over both):
      bikesim_local     (default) UDPv4 restricted to 127.0.0.1 by interfaceWhiteList, unicast-only discovery
                        (metatraffic unicast locator + initial peer 127.0.0.1, no multicast locator). Interoperates
                        with other DDS implementations (e.g. Cyclone DDS) on the same host.
      bikesim_local_shm shared memory only: no socket at all; Fast DDS peers on this host only.
  - intra-process delivery OFF: otherwise an in-process reader's listener runs inside the publisher's write().
  The domain id is not taken from here: the programs pass it (bikesim default 42, never 0).
  `is_default_profile="true"` confines participants created without naming a profile too, also when this file
  is loaded through FASTRTPS_DEFAULT_PROFILES_FILE.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <library_settings>
      <intraprocess_delivery>OFF</intraprocess_delivery>
    </library_settings>

    <transport_descriptors>
      <transport_descriptor>
        <transport_id>bikesim_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>bikesim_shm_only</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="bikesim_local" is_default_profile="true">
      <rtps>
        <name>bikesim</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>bikesim_udp_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="bikesim_local_shm">
      <rtps>
        <name>bikesim</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>bikesim_shm_only</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
