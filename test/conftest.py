"""pytest configuration: quiet MediaPipe's C++ logging and use a non-GUI plot backend."""
import os

os.environ.setdefault('GLOG_minloglevel', '2')
os.environ.setdefault('TF_CPP_MIN_LOG_LEVEL', '2')
os.environ.setdefault('MPLBACKEND', 'Agg')
