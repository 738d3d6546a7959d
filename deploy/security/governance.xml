<?xml version="1.0" encoding="UTF-8"?>
<!-- plan3d's DDS Security governance (OMG DDS Security 1.1, section 9.4.1.2), a template:
     tools/make-security fills in @DOMAIN_MIN@ / @DOMAIN_MAX@ and signs it with the station's CA
     (S/MIME, governance.p7s). It applies to every participant on those domains.
     The settings are SROS2's defaults (ROS 2's `ros2 security` keystores), the most used
     DDS Security deployment: only authenticated participants take part, discovery and liveliness
     are encrypted, every message is signed, and every plan3d topic is encrypted and
     access-controlled for reading and writing, so who may write or read what is decided by the
     permissions document (permissions.xml) alone. -->
<dds>
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range>
      </domains>
      <!-- A participant without a certificate of this station's CA is ignored: it discovers
           no endpoint and receives no sample. -->
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <!-- Joining the domain at all needs a grant in the permissions document. -->
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <!-- The first matching rule applies. A topic no rule matches is refused on this domain:
             a new plan3d topic must fall under one of these and be granted in permissions.xml. -->
        <topic_rule>
          <topic_expression>rt/plan3d/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <!-- The planning service: rq/plan3d/planRequest and rr/plan3d/planReply. -->
        <topic_rule>
          <topic_expression>rq/plan3d/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <topic_rule>
          <topic_expression>rr/plan3d/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
        <!-- ROS 2's node graph (docs/DDS.md, "Seen by ROS 2"): every plan3d participant writes it. -->
        <topic_rule>
          <topic_expression>ros_discovery_info</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
