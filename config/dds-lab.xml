<?xml version="1.0" encoding="UTF-8"?>
<!--
  bikesim DDS profile for THE LAB RIG ONLY: the daemon on the rig PC publishes to the visualization PC
  (Unity or any DDS tool) over a dedicated Ethernet link. NEVER used on a development machine or in CI:
  no test loads this file except a parse check that creates no participant.

  Before use, edit the two addresses to the lab network:
    RIG_ADDRESS  192.168.50.10  the rig PC's address on the lab interface (the only interface DDS may use)
    VIS_ADDRESS  192.168.50.20  the visualization PC (unicast discovery peer; no multicast on the lab link)
  Select it with `bikesimd` config key dds.profile_file = "/etc/bikesim/dds-lab.xml", dds.profile = "bikesim_lab",
  and the same domain id on both sides (bikesim default 42).
  One transport (UDPv4) per participant; intra-process delivery off (see dds-local.xml for why).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <library_settings>
      <intraprocess_delivery>OFF</intraprocess_delivery>
    </library_settings>

    <transport_descriptors>
      <transport_descriptor>
        <transport_id>bikesim_udp_lab</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>192.168.50.10</address>  <!-- RIG_ADDRESS -->
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="bikesim_lab">
      <rtps>
        <name>bikesim-rig</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>bikesim_udp_lab</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>192.168.50.10</address></udpv4></locator>  <!-- RIG_ADDRESS -->
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>192.168.50.10</address></udpv4></locator>  <!-- RIG_ADDRESS -->
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>192.168.50.20</address></udpv4></locator>  <!-- VIS_ADDRESS -->
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
