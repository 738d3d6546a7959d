<?xml version="1.0" encoding="UTF-8"?>
<!-- plan3d's DDS Security permissions (OMG DDS Security 1.1, section 9.4.1.3), a template:
     tools/make-security fills in the station (@STATION@, the O= of every subject name), the
     validity and the domains, and signs it with the station's CA (S/MIME, permissions.p7s).
     One grant per identity: each service and each client role gets a certificate whose subject
     is its grant's subject_name. A grant allows exactly the topics its role uses; anything else
     is denied (DENY by default), so e.g. only an operator may write rq/plan3d/planRequest and
     rt/plan3d/cancel, only the mapping service the map, only scoring workers scoring results.
     Adding a topic to plan3d means adding it to the grants of its writers and readers here. -->
<dds>
  <permissions>
    <!-- mapping: the mapping service (plan3d serve mapping): depth images and point clouds in, the map out. -->
    <grant name="plan3d_mapping">
      <subject_name>CN=plan3d-mapping,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>rt/plan3d/octomap</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/status</topic>
          <topic>ros_discovery_info</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rt/plan3d/depth/image</topic>
          <topic>rt/plan3d/depth/camera_info</topic>
          <topic>rt/plan3d/depth/pose</topic>
          <topic>rt/plan3d/points</topic>
          <topic>rt/plan3d/points/origin</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
    <!-- graph: the graph service (plan3d serve graph): the map in, the candidate graph out. -->
    <grant name="plan3d_graph">
      <subject_name>CN=plan3d-graph,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>rt/plan3d/graph</topic>
          <topic>rt/plan3d/candidates</topic>
          <topic>rt/plan3d/status</topic>
          <topic>ros_discovery_info</topic>
          <topic>rr/plan3d/graphReply</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rt/plan3d/octomap</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/depth/pose</topic>
          <topic>rt/plan3d/points/origin</topic>
          <topic>rq/plan3d/graphRequest</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
    <!-- planner: the planning service and scoring coordinator (plan3d serve planner): requests and cancels in, replies, plans and scoring work out; the live map in (map_source live). -->
    <grant name="plan3d_planner">
      <subject_name>CN=plan3d-planner,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>rr/plan3d/planReply</topic>
          <topic>rt/plan3d/progress</topic>
          <topic>rt/plan3d/plan</topic>
          <topic>rt/plan3d/path</topic>
          <topic>rt/plan3d/plan_markers</topic>
          <topic>rt/plan3d/geo_path</topic>
          <topic>rt/plan3d/status</topic>
          <topic>rt/plan3d/scoring/jobs</topic>
          <topic>rt/plan3d/scoring/tasks</topic>
          <topic>ros_discovery_info</topic>
          <topic>rq/plan3d/graphRequest</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rq/plan3d/planRequest</topic>
          <topic>rt/plan3d/cancel</topic>
          <topic>rt/plan3d/status</topic>
          <topic>rt/plan3d/scoring/results</topic>
          <topic>rt/plan3d/octomap</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/depth/pose</topic>
          <topic>rt/plan3d/points/origin</topic>
          <topic>rt/plan3d/graph</topic>
          <topic>rr/plan3d/graphReply</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
    <!-- scoring: a scoring worker (plan3d serve scoring): jobs and tasks in, results out. -->
    <grant name="plan3d_scoring">
      <subject_name>CN=plan3d-scoring,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>rt/plan3d/scoring/results</topic>
          <topic>rt/plan3d/status</topic>
          <topic>ros_discovery_info</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rt/plan3d/scoring/jobs</topic>
          <topic>rt/plan3d/scoring/tasks</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
    <!-- station: plan3d up: mapping, graph and planner in one participant (their three grants together). -->
    <grant name="plan3d_station">
      <subject_name>CN=plan3d-station,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>rt/plan3d/octomap</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/status</topic>
          <topic>ros_discovery_info</topic>
          <topic>rt/plan3d/graph</topic>
          <topic>rt/plan3d/candidates</topic>
          <topic>rr/plan3d/planReply</topic>
          <topic>rt/plan3d/progress</topic>
          <topic>rt/plan3d/plan</topic>
          <topic>rt/plan3d/path</topic>
          <topic>rt/plan3d/plan_markers</topic>
          <topic>rt/plan3d/geo_path</topic>
          <topic>rt/plan3d/scoring/jobs</topic>
          <topic>rt/plan3d/scoring/tasks</topic>
          <topic>rq/plan3d/graphRequest</topic>
          <topic>rr/plan3d/graphReply</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rt/plan3d/depth/image</topic>
          <topic>rt/plan3d/depth/camera_info</topic>
          <topic>rt/plan3d/depth/pose</topic>
          <topic>rt/plan3d/points</topic>
          <topic>rt/plan3d/points/origin</topic>
          <topic>rt/plan3d/octomap</topic>
          <topic>rq/plan3d/planRequest</topic>
          <topic>rt/plan3d/cancel</topic>
          <topic>rt/plan3d/status</topic>
          <topic>rt/plan3d/scoring/results</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/graph</topic>
          <topic>rq/plan3d/graphRequest</topic>
          <topic>rr/plan3d/graphReply</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
    <!-- operator: an operator's client (plan3d call, echo): may request and cancel plans, reads everything a viewer reads. -->
    <grant name="plan3d_operator">
      <subject_name>CN=plan3d-operator,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>rq/plan3d/planRequest</topic>
          <topic>rt/plan3d/cancel</topic>
          <topic>ros_discovery_info</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rr/plan3d/planReply</topic>
          <topic>rt/plan3d/progress</topic>
          <topic>rt/plan3d/plan</topic>
          <topic>rt/plan3d/path</topic>
          <topic>rt/plan3d/plan_markers</topic>
          <topic>rt/plan3d/geo_path</topic>
          <topic>rt/plan3d/octomap</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/graph</topic>
          <topic>rt/plan3d/candidates</topic>
          <topic>rt/plan3d/status</topic>
          <topic>ros_discovery_info</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
    <!-- viewer: a read-only viewer (plan3d echo, RViz): reads maps, graph, plans, progress and status; writes nothing but its own node info. It cannot request or cancel a plan. -->
    <grant name="plan3d_viewer">
      <subject_name>CN=plan3d-viewer,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>ros_discovery_info</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rt/plan3d/plan</topic>
          <topic>rt/plan3d/path</topic>
          <topic>rt/plan3d/plan_markers</topic>
          <topic>rt/plan3d/geo_path</topic>
          <topic>rt/plan3d/progress</topic>
          <topic>rt/plan3d/octomap</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/graph</topic>
          <topic>rt/plan3d/candidates</topic>
          <topic>rt/plan3d/status</topic>
          <topic>ros_discovery_info</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
    <!-- drone: the drone's camera bridge (or plan3d fly): depth images, poses and point clouds out; the mapping service's updates and latched map sequence in (fly --wait-integrated), not the map. -->
    <grant name="plan3d_drone">
      <subject_name>CN=plan3d-drone,O=@STATION@</subject_name>
      <validity><not_before>@NOT_BEFORE@</not_before><not_after>@NOT_AFTER@</not_after></validity>
      <allow_rule>
        <domains><id_range><min>@DOMAIN_MIN@</min><max>@DOMAIN_MAX@</max></id_range></domains>
        <publish><topics>
          <topic>rt/plan3d/depth/image</topic>
          <topic>rt/plan3d/depth/camera_info</topic>
          <topic>rt/plan3d/depth/pose</topic>
          <topic>rt/plan3d/points</topic>
          <topic>rt/plan3d/points/origin</topic>
          <topic>ros_discovery_info</topic>
        </topics></publish>
        <subscribe><topics>
          <topic>rt/plan3d/occupancy_updates</topic>
          <topic>rt/plan3d/octomap/sequence</topic>
        </topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
