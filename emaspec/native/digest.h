/* Every kernel library records the SHA-256 of its source, passed by emaspec.native.build. */
#ifndef EM_SOURCE_DIGEST
#error "build with python -m emaspec.native.build (it defines EM_SOURCE_DIGEST)"
#endif
const char em_source_digest[] = EM_SOURCE_DIGEST;
