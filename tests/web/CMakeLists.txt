# Web tests (native build): the WebAssembly sub-build's own ctest (the runtime
# suite under node), the JS module under node's test runner, the page in
# headless chromium, and a smoke run of the blend benchmark. Registered only
# when the sub-build exists (emscripten installed: cmake/wasm_subbuild.cmake).
if(NOT MIMIK_WASM_DIR)
  return()
endif()

add_executable(web-bench-native web_bench_native.cpp)
target_link_libraries(web-bench-native PRIVATE mimik)
target_compile_options(web-bench-native PRIVATE ${MIMIK_CXX_WARNINGS})

set(web_dir ${MIMIK_WASM_DIR}/web)
add_test(NAME web.runtime COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${MIMIK_WASM_DIR} --output-on-failure)
add_test(NAME web.module COMMAND ${MIMIK_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/module.test.mjs)
add_test(NAME web.stream COMMAND ${MIMIK_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/weights_stream.test.mjs)
add_test(NAME web.serve COMMAND ${MIMIK_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/serve.test.mjs)
set_tests_properties(web.module web.serve PROPERTIES ENVIRONMENT "MIMIK_WEB_DIR=${web_dir}")
if(TARGET mimik-conference)
  # The page's reading of weight messages against mimik-conference's, line by line.
  add_test(NAME web.conference_parity COMMAND ${MIMIK_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/conference_parity.test.mjs)
  set_tests_properties(web.conference_parity PROPERTIES ENVIRONMENT
                       "MIMIK_WEB_DIR=${web_dir};MIMIK_CONFERENCE=$<TARGET_FILE:mimik-conference>")
endif()
add_test(NAME web.bench_smoke COMMAND ${MIMIK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_blend.mjs
                                      --native $<TARGET_FILE:web-bench-native> --wasm ${web_dir} --smoke)
if(TARGET mimik-bake AND TARGET mimik_bake)
  add_test(NAME web.browser COMMAND ${MIMIK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                                    --bake $<TARGET_FILE:mimik-bake> --wasm ${web_dir}
                                    --out ${CMAKE_CURRENT_BINARY_DIR}/browser)
  # 77: chromium or playwright-core absent. Not in parallel with other tests:
  # the frame time it records is a measurement.
  set_tests_properties(web.browser PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL ON TIMEOUT 300)
endif()
