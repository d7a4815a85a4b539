/*
 * Headless GL for Debian's X-only VTK.
 *
 * Debian's VTK resolves core gl* calls through the global symbol scope and every newer entry point
 * through GLEW, which asks glXGetProcAddressARB. For OSMesa to serve both, libOSMesa must be ahead
 * of libOpenGL/libGL in the lookup order (this library depends on it and is loaded first) and the
 * GLX lookup must be answered by OSMesa (the two functions below). Nothing here touches a context:
 * vtkZooOSMesaRenderWindow creates it and checks that this library really is in front.
 */
#include <GL/osmesa.h>

typedef void (*zooGLProc)(void);

/* The marker vtkZooOSMesaRenderWindow looks up to confirm the preload is active. */
int zooOSMesaPreloadActive(void)
{
  return 1;
}

zooGLProc glXGetProcAddressARB(const unsigned char* name)
{
  return (zooGLProc)OSMesaGetProcAddress((const char*)name);
}

zooGLProc glXGetProcAddress(const unsigned char* name)
{
  return (zooGLProc)OSMesaGetProcAddress((const char*)name);
}
