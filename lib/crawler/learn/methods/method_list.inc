// The registered learning methods, one line each: CRAWLER_METHOD(f) names the function
// (defined in the method's own file in this folder) that returns its learn::MethodInfo.
CRAWLER_METHOD(gaIsMethod)
CRAWLER_METHOD(naiveGaMethod)
CRAWLER_METHOD(sgaMethod)
CRAWLER_METHOD(cmaesMethod)
CRAWLER_METHOD(xnesMethod)
CRAWLER_METHOD(cemMethod)
CRAWLER_METHOD(randomSearchMethod)
