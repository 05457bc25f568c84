# Reliability (docs/TESTING.md): malformed inputs, Vulkan faults, soak and determinism, all
# through the `moire` binary (so they run unchanged under the asan preset). That page says what
# each checks.
set(MOIRE_RELIABILITY ${CMAKE_CURRENT_SOURCE_DIR})

# The corpus is generated: the committed files must be what tools/make_bad_corpus.py writes.
add_test(NAME Corpus.MatchesItsGenerator
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/make_bad_corpus.py --check
          --out ${PROJECT_SOURCE_DIR}/tests/data/bad)
# Every malformed input: exit 2, one "moire: error:" line naming file and field, nothing left.
add_test(NAME Corpus.BadInputs
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_corpus.py $<TARGET_FILE:moire>
          ${PROJECT_SOURCE_DIR}/tests/data/bad ${PROJECT_SOURCE_DIR}/shaders)
set_tests_properties(Corpus.BadInputs PROPERTIES TIMEOUT 600)
# The image cases again, through `moire envmap convert` (it reads files by path, like compare).
add_test(NAME Corpus.BadImagesThroughEnvmapConvert
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_corpus.py $<TARGET_FILE:moire>
          ${PROJECT_SOURCE_DIR}/tests/data/bad ${PROJECT_SOURCE_DIR}/shaders --envmap-convert)
set_tests_properties(Corpus.BadImagesThroughEnvmapConvert PROPERTIES TIMEOUT 300)
# No OpenImageIO ICC over-read through the by-path readers: valgrind on compare and envmap
# convert of the PNG and JPEG that trigger it (run_no_overread.py; 77: valgrind missing, local).
add_test(NAME Corpus.NoIccOverReadFromFiles
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_no_overread.py $<TARGET_FILE:moire>
          ${PROJECT_SOURCE_DIR}/tests/data/fuzz $<$<BOOL:${MOIRE_SANITIZE}>:--asan>)
set_tests_properties(Corpus.NoIccOverReadFromFiles PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
# The same from memory (glTF textures): the unit tests of the fuzz findings under memcheck
# (run_memcheck_gtest.py; about 6 s).
add_test(NAME Corpus.NoOverReadFromMemory
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_memcheck_gtest.py
          $<TARGET_FILE:moire_io_tests>
          "IoImage.FuzzFindings*:IoImage.IccProfile*:IoImage.MalformedIccProfileIsIgnored:IoImage.Lying*:IoImage.Exr*:IoImage.HandBuiltExrDecodes:IoImage.FilesGetTheSamePrePassAsMemory"
          $<$<BOOL:${MOIRE_SANITIZE}>:--asan>)
set_tests_properties(Corpus.NoOverReadFromMemory PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# Fault injection (MOIRE_FAULT): every 5th injection point of a small render for device loss,
# every 9th / 13th for the two out-of-memory results, every fence wait for the time-out, and the
# deliberate leak that the teardown check must turn into a failure. Strides keep the run near
# 1 minute on 2 cores; docs/TESTING.md gives the full-sweep result.
set(MOIRE_FAULT_SCENE ${PROJECT_SOURCE_DIR}/scenes/default.json)
foreach(spec "device_lost;5;1" "oom;9;2" "host_oom;13;5" "timeout;1;1")
  list(GET spec 0 kind)
  list(GET spec 1 stride)
  list(GET spec 2 offset)
  add_test(NAME Faults.${kind}
    COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_faults.py $<TARGET_FILE:moire>
            ${MOIRE_FAULT_SCENE} ${kind} --stride ${stride} --offset ${offset})
  set_tests_properties(Faults.${kind} PROPERTIES TIMEOUT 600)
endforeach()
# A real fence time-out (--timeout 0.000001 on a 512x512 render): exit 2, no crash.
add_test(NAME Faults.RealTimeout
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_faults.py $<TARGET_FILE:moire>
          ${MOIRE_FAULT_SCENE} real_timeout)
add_test(NAME Faults.LeakFailsTheProcess
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_faults.py $<TARGET_FILE:moire>
          ${MOIRE_FAULT_SCENE} leak)

# Synchronization validation is really on when VK_LAYER_ENABLES asks for it (tools/dev
# test-sync relies on that): a clean render stays clean, barriers that wait for nothing are
# reported as SYNC-HAZARD.
add_test(NAME Faults.SyncValidationSeesAHazard
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_faults.py $<TARGET_FILE:moire>
          ${MOIRE_FAULT_SCENE} sync_hazard)

# 10 processes per path, byte-identical EXR output; the CPU reference threaded and not.
foreach(spec "gpu;;default" "gpu;render.aa.samples=4;msaa4" "cpu;--threads=1;single"
        "cpu;--threads=4;threads4")
  list(GET spec 0 backend)
  list(GET spec 1 extra)
  list(GET spec 2 label)
  set(args)
  if(extra MATCHES "^--threads=(.*)")
    set(args --threads ${CMAKE_MATCH_1})
  elseif(extra)
    set(args --set ${extra})
  endif()
  add_test(NAME Determinism.${backend}_${label}
    COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_determinism.py $<TARGET_FILE:moire>
            ${MOIRE_FAULT_SCENE} ${backend} ${args})
endforeach()

# 1000 renders in one process: resident memory grows < 5 MB, device memory constant, every
# output identical to the first (moire soak exits 1 otherwise).
# Under the ASan preset resident memory also holds ASan's quarantine of freed blocks (256 MB by
# default, ASAN_OPTIONS quarantine_size_mb), which fills during the run: the growth measured
# there is the quarantine, not a leak (measured 207 MB for the GPU soak, 60 MB for the viewer's
# 1000 frames), so the limit is the quarantine plus the 5 MB. Leaks are LeakSanitizer's job and
# the release build's, where the 5 MB bound holds.
if(MOIRE_SANITIZE)
  set(MOIRE_SOAK_RSS_MB 261)
else()
  set(MOIRE_SOAK_RSS_MB 5)
endif()
add_test(NAME Soak.Gpu1000Renders
  COMMAND $<TARGET_FILE:moire> soak ${MOIRE_FAULT_SCENE} --renders 1000 --size 16x16
          --max-rss-growth-mb ${MOIRE_SOAK_RSS_MB} --json)
set_tests_properties(Soak.Gpu1000Renders PROPERTIES TIMEOUT 600 ENVIRONMENT "MOIRE_VALIDATION=0")
add_test(NAME Soak.Cpu1000Renders
  COMMAND $<TARGET_FILE:moire> soak ${MOIRE_FAULT_SCENE} --backend cpu --threads 2 --renders 1000
          --size 16x16 --max-rss-growth-mb ${MOIRE_SOAK_RSS_MB} --json)
set_tests_properties(Soak.Cpu1000Renders PROPERTIES TIMEOUT 600)

# 1000 frames of `moire view` under X (tools/dev test starts Xvfb) while settings that rebuild
# pipelines, targets, the swapchain and the shaders keep changing: resident memory grows < 5 MB
# after the warm-up cycle, device memory is the same at the end of every cycle.
add_test(NAME Soak.Viewer1000Frames
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_viewer_soak.py $<TARGET_FILE:moire>
          ${MOIRE_FAULT_SCENE} --shaders ${PROJECT_SOURCE_DIR}/shaders --frames 1000
          --max-rss-growth-mb ${MOIRE_SOAK_RSS_MB})
set_tests_properties(Soak.Viewer1000Frames PROPERTIES TIMEOUT 600)

# The Khronos glTF-Validator's test corpus (../shared/assets/gltf-validator, 372 assets with the
# validator's reports): every asset the validator accepts renders, every other one renders or is
# refused with one error line, nothing crashes or hangs (run_gltf_validator.py; exit 77 = corpus
# missing, a failure under CI). The CPU backend at 32x32, two assets at a time.
# $MOIRE_ASSETS, when set at test time, wins over ../shared/assets (as in tests/support).
add_test(NAME Corpus.GltfValidator
  COMMAND ${Python3_EXECUTABLE} ${MOIRE_RELIABILITY}/run_gltf_validator.py $<TARGET_FILE:moire>
          ${PROJECT_SOURCE_DIR}/../shared/assets/gltf-validator --jobs 2
          $<$<BOOL:${MOIRE_SANITIZE}>:--asan>)
set_tests_properties(Corpus.GltfValidator PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
