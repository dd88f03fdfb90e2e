// The viewer page, bundled from viewer/ at build time (viewer/viewer.cmake), linked in as
// bytes: POSEGEO_VIEWER_PAGE_FILE is build/viewer/page.html (empty when npm was missing).
#ifndef POSEGEO_VIEWER_PAGE_FILE
#error "POSEGEO_VIEWER_PAGE_FILE must name the bundled page (viewer/viewer.cmake sets it)"
#endif

__asm__(
    ".pushsection .rodata\n"
    ".balign 16\n"
    ".globl posegeo_viewer_page_begin\n"
    ".hidden posegeo_viewer_page_begin\n"
    "posegeo_viewer_page_begin:\n"
    ".incbin \"" POSEGEO_VIEWER_PAGE_FILE "\"\n"
    ".globl posegeo_viewer_page_end\n"
    ".hidden posegeo_viewer_page_end\n"
    "posegeo_viewer_page_end:\n"
    ".byte 0\n"
    ".popsection\n");
