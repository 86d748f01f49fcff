# Robustness and deployment tests (label integration): fault injection against the real diagd
# and diagctl, the Compose file, and the nginx load-balanced deployment on loopback.

# deploy/docker-compose.yml, nginx-grpc.conf and prometheus.yml: one writer, read-only
# replicas on its volume, nginx routes, Prometheus targets (skipped without docker-compose).
add_test(NAME deploy_compose_config
  COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/deploy_compose_test.py"
          "${CMAKE_SOURCE_DIR}/deploy" "$<TARGET_FILE:diagd>")
set_tests_properties(deploy_compose_config PROPERTIES
  LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 60)

# deploy/k8s/build: the Indexed Job, the merge Job and bdxtool's build-shard flags agree.
add_test(NAME deploy_k8s_manifests
  COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/deploy_k8s_test.py"
          "${CMAKE_SOURCE_DIR}/deploy" "$<TARGET_FILE:bdxtool>")
set_tests_properties(deploy_k8s_manifests PROPERTIES LABELS integration TIMEOUT 60)

# deploy/k8s rendered by kubectl kustomize: writer, replicas, probes, ports, Services.
add_test(NAME deploy_k8s_serving
  COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/deploy_k8s_serving_test.py"
          "${CMAKE_SOURCE_DIR}/deploy" "$<TARGET_FILE:diagd>")
set_tests_properties(deploy_k8s_serving PROPERTIES
  LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 60)

# The nginx tests share tests/nginx_process.cc (nginx + the shipped config on loopback).
foreach(t fault_injection_test deploy_nginx_lb_test deploy_nginx_routing_test)
  set(extra_sources "")
  if(t MATCHES "^deploy_nginx_")
    set(extra_sources nginx_process.cc)
  endif()
  bdx_add_test(${t}
    SOURCES ${t}.cc ${extra_sources}
    LIBS bdx_service_test_support bdx_proto bdx_io SQLite::SQLite3
    LABELS integration)
  target_compile_definitions(${t} PRIVATE
    BDX_DIAGD_PATH="$<TARGET_FILE:diagd>" BDX_DIAGCTL_PATH="$<TARGET_FILE:diagctl>"
    BDX_DEPLOY_DIR="${CMAKE_SOURCE_DIR}/deploy")
  add_dependencies(${t} diagd diagctl)
endforeach()

# The README's commands, as written, against a real diagd serving the shipped database.
add_test(NAME readme_commands
    COMMAND python3 "${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.py"
            "${CMAKE_SOURCE_DIR}" "$<TARGET_FILE:diagd>" "$<TARGET_FILE:diagctl>")
set_tests_properties(readme_commands PROPERTIES LABELS integration TIMEOUT 300)
