<?xml version="1.0" encoding="UTF-8"?>
<!--
  bikesim DDS profiles for THE LAB LINK ONLY: the daemon on the rig PC publishes to the visualization PC
  (bikesim-bridge, bikesimctl pose, Unity or any DDS tool) over a dedicated Ethernet link. NEVER used on a
  development machine or in CI; its one test (tests/dds/lab_veth.sh) runs it between two network namespaces of its
  own making joined by one veth pair.

  Two addresses, each marked by a comment on its line:
    RIG_ADDRESS  192.168.50.10  the rig PC's address on the lab interface (the only interface the rig's DDS uses)
    VIS_ADDRESS  192.168.50.20  the visualization PC's address on that link (no multicast on the lab link: each
                                side names the other as its unicast discovery peer)
  Edit them by hand, or substitute them on the marked lines only, e.g.
    sed -e '/RIG_ADDRESS -->/s/192\.168\.50\.10/RIG/' -e '/VIS_ADDRESS -->/s/192\.168\.50\.20/VIS/' dds-lab.xml
  Profiles:
    bikesim_lab      the rig PC (bikesimd: dds.profile_file = "dds-lab.xml"; the first profile, so it is the one
                     the daemon takes)
    bikesim_lab_vis  the visualization PC (bikesim-bridge / bikesimctl pose --dds-profile-file dds-lab.xml
                     --dds-profile bikesim_lab_vis --allow-remote)
  Both sides use the same domain id (bikesim default 42).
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
      <transport_descriptor>
        <transport_id>bikesim_udp_lab_vis</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>192.168.50.20</address>  <!-- VIS_ADDRESS -->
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

    <participant profile_name="bikesim_lab_vis">
      <rtps>
        <name>bikesim-visualization</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>bikesim_udp_lab_vis</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>192.168.50.20</address></udpv4></locator>  <!-- VIS_ADDRESS -->
        </defaultUnicastLocatorList>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>192.168.50.20</address></udpv4></locator>  <!-- VIS_ADDRESS -->
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>192.168.50.10</address></udpv4></locator>  <!-- RIG_ADDRESS -->
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
