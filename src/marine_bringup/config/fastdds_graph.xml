<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The Fast DDS participant profile of a run's processes (the orchestrator sets
  FASTRTPS_DEFAULT_PROFILES_FILE to it unless the user has set one).

  The participants announce themselves every 0.25 s instead of Fast DDS's 3 s,
  so that a new participant on the run's domain (a stranger on the loop) is
  discovered within about half a second however its own announcements fared:
  found 0.33-0.61 s after it joined, against 0.25-2.97 s for the match alone
  with the default (docs/usage.md, "Strangers on the loop").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="marine_graph" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>250000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
