# diagd: the gRPC server. bdx_server holds everything but main() so tests can embed it.
add_library(bdx_server options.cc validation.cc database_registry.cc extractor_pool.cc
                       auth.cc grpc_status.cc log_safe.cc diagnose_stream.cc
                       metrics.cc diagnose_response.cc diagnosis_service.cc diagnosis_bearings.cc
                       database_admin_service.cc server.cc
                       regeneration_request.cc job_manager.cc
                       asset_catalog.cc asset_history_writer.cc asset_registration.cc
                       asset_service.cc)
target_compile_definitions(bdx_server PRIVATE BDX_VERSION="${PROJECT_VERSION}")
target_link_libraries(bdx_server
  PUBLIC bdx_proto bdx_proto_convert bdx_cli bdx_core bdx_match bdx_build bdx_dsp gRPC::grpc++
         spdlog::spdlog prometheus-cpp::core prometheus-cpp::pull
  PRIVATE gRPC::grpc++_reflection)

add_executable(diagd diagd_main.cc)
# The shipped default database, for a first start from the build tree (--default-db overrides).
target_compile_definitions(diagd PRIVATE
  BDX_DEFAULT_DB_PATH="${CMAKE_SOURCE_DIR}/deploy/default.db")
target_link_libraries(diagd PRIVATE bdx_server)

bdx_add_test(server_options_test SOURCES options_test.cc LIBS bdx_server LABELS unit)
bdx_add_test(server_validation_test SOURCES validation_test.cc LIBS bdx_server LABELS unit)
bdx_add_test(server_extractor_pool_test SOURCES extractor_pool_test.cc LIBS bdx_server
             LABELS unit)
bdx_add_test(server_regeneration_request_test SOURCES regeneration_request_test.cc
             LIBS bdx_server LABELS unit)
bdx_add_test(server_auth_limits_test SOURCES auth_limits_test.cc LIBS bdx_server LABELS unit)
bdx_add_test(server_asset_history_writer_test SOURCES asset_history_writer_test.cc
             LIBS bdx_server SQLite::SQLite3 LABELS unit)
