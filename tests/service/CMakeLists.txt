# The systemd units against systemd's own tools, when they are installed: systemd-analyze
# verify finds nothing to say, and handd.service's exposure rating is 2.0 or lower.
find_program(SYSTEMD_ANALYZE systemd-analyze)
if(SYSTEMD_ANALYZE)
    add_test(NAME Service.UnitsVerify
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-units ${SYSTEMD_ANALYZE}
                     $<TARGET_FILE:handd> ${PROJECT_SOURCE_DIR}/systemd)
    # --threshold is in tenths of the printed figure: 20 is 2.0.
    add_test(NAME Service.SecurityRatingAtMost2
             COMMAND ${SYSTEMD_ANALYZE} security --offline=yes --threshold=20
                     ${PROJECT_SOURCE_DIR}/systemd/handd.service)
    add_test(NAME Service.DdsSecurityRatingAtMost2
             COMMAND ${SYSTEMD_ANALYZE} security --offline=yes --threshold=20
                     ${PROJECT_SOURCE_DIR}/systemd/handd-dds.service)
else()
    message(STATUS "handd: systemd-analyze not found: the unit checks are not run")
endif()
