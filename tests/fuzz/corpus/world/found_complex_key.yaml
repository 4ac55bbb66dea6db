rows:
 ? count: 14צה gth-1